#include "granflow/fitting/lateral_stress_ratio.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "granflow/fitting/bin_selection.hpp"
#include "granflow/fitting/friction_measure.hpp"
#include "granflow/fitting/profile_data.hpp"
#include "granflow/io/error.hpp"
#include "parameter_covariance.hpp"
#include "pooled_variance.hpp"

namespace granflow::fitting {
namespace {

constexpr double kWallDistance = 2.0;    // d: bulk bins' centres at least this far from both sidewalls
constexpr std::size_t kVariancePool = 8;  // the rheology fit's FitOptions::variance_pool
constexpr std::size_t kMinBins = 8;

// x_i of the design matrix: K*(I, w) = x · θ
Eigen::Vector4d design_row(double I, double w) { return {1.0 - w, (1.0 - w) * I, w, w * I}; }

// θ of the fitted form as the four k: linear_I's (k0, k1) is both states' line.
Eigen::Matrix<double, 4, Eigen::Dynamic> parameter_map(LateralStressForm form) {
  if (form == LateralStressForm::linear_I_q6) return Eigen::Matrix4d::Identity();
  Eigen::Matrix<double, 4, 2> m;
  m << 1, 0, 0, 1, 1, 0, 0, 1;
  return m;
}

}  // namespace

const char* name_of(LateralStressForm form) {
  return form == LateralStressForm::linear_I ? "linear_I" : "linear_I_q6";
}

LateralStressForm lateral_stress_form_named(const std::string& name) {
  if (name == "linear_I") return LateralStressForm::linear_I;
  if (name == "linear_I_q6") return LateralStressForm::linear_I_q6;
  throw Error("lateral stress form \"" + name + "\" is not one of linear_I, linear_I_q6");
}

double LateralStressRatio::at(double I, double weight) const {
  const double I_c = std::clamp(I, I_min, I_max);
  return design_row(I_c, weight).dot(Eigen::Vector4d(k[0], k[1], k[2], k[3]));
}

void LateralStressBins::add(const io::Profiles& p, const std::string& input) {
  for (const char* name : {"phi", "q6", "stress_zz"})
    if (!p.mean.count(name) || !p.std.count(name))
      throw Error(input + ": has no /mean/" + std::string(name) + " and /std/" + name +
                  "; the lateral stress ratio needs phi, q6 and stress_zz");
  const ContinuumMeasure continuum = continuum_measure(p, input);
  const io::SectionMap P_h = hydrostatic_pressure(p);
  const io::SectionMap& phi = p.mean.at("phi");
  const SelectionRules rules;
  const double half_width = 0.5 * p.scene.channel.width;
  const double bin_dy = p.ny() > 1 ? p.y[1] - p.y[0] : p.scene.measure.bin_dy;
  for (Eigen::Index c = 0; c < Eigen::Index(p.nz()); ++c) {
    if (half_width - std::abs(p.z[c]) < kWallDistance * p.scene.particles.diameter) continue;
    const double H = free_surface_height(p.y, phi.col(c), bin_dy);
    for (Eigen::Index r = 0; r < Eigen::Index(p.ny()); ++r) {
      const double sigma_zz = p.mean.at("stress_zz")(r, c), s_zz = p.std.at("stress_zz")(r, c);
      const double I_c = continuum.I(r, c), q6 = p.mean.at("q6")(r, c), P = P_h(r, c);
      if (!std::isfinite(sigma_zz) || !std::isfinite(s_zz) || !std::isfinite(q6) || !std::isfinite(I_c) ||
          !(P > 0.0))
        continue;
      if (!(I_c >= rules.I_floor) || p.y[r] < rules.base_exclusion || H - p.y[r] < rules.surface_exclusion) continue;
      I.push_back(I_c);
      this->q6.push_back(q6);
      ratio.push_back(-sigma_zz / P);  // K* = −σzz/P_h
      ratio_std.push_back(s_zz / P);
      source.push_back(input);
    }
  }
}

LateralStressRatio fit_lateral_stress_ratio(const LateralStressBins& bins, double q6_disordered, double q6_ordered,
                                            LateralStressForm form) {
  const std::size_t n = bins.size();
  if (n < kMinBins)
    throw Error("lateral stress ratio: " + std::to_string(n) + " bulk bins, the fit needs at least " +
                std::to_string(kMinBins));
  // The pooled std of each bin's K* (pooled over its input's bins nearest in ln I).
  FitData as_bins(n);
  for (std::size_t i = 0; i < n; ++i) {
    as_bins[i].I = bins.I[i];
    as_bins[i].mu_std = bins.ratio_std[i];
    as_bins[i].source = bins.source[i];
  }
  const std::vector<double> s = pooled_std(as_bins, &FitBin::mu_std, kVariancePool);

  // Whitened least squares: J θ ≈ K*/s̃, with k = M θ (parameter_map).
  const Eigen::MatrixXd M = parameter_map(form);
  const Eigen::Index m = M.cols();
  Eigen::MatrixXd J(n, m);
  Eigen::VectorXd b(n);
  LateralStressRatio law;
  law.form = form;
  law.I_min = HUGE_VAL, law.I_max = -HUGE_VAL;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(s[i] > 0.0))
      throw Error("lateral stress ratio: a bin of " + bins.source[i] + " at I = " + std::to_string(bins.I[i]) +
                  " has no spread over its sets (std of stress_zz 0 in all its neighbours)");
    const double w = (bins.q6[i] - q6_disordered) / (q6_ordered - q6_disordered);
    J.row(Eigen::Index(i)) = design_row(bins.I[i], w).transpose() * M / s[i];
    b[Eigen::Index(i)] = bins.ratio[i] / s[i];
    law.I_min = std::min(law.I_min, bins.I[i]), law.I_max = std::max(law.I_max, bins.I[i]);
  }
  const std::optional<Eigen::MatrixXd> unscaled = parameter_covariance(J);
  if (!unscaled)
    throw Error("lateral stress ratio: the " + std::to_string(n) +
                " bulk bins do not determine both states' lines (too few ordered or disordered bins, or one I)");
  const Eigen::VectorXd theta = J.colPivHouseholderQr().solve(b);
  const Eigen::Vector4d k = M * theta;
  for (int i = 0; i < 4; ++i) law.k[std::size_t(i)] = k[i];
  const Eigen::VectorXd whitened = J * theta - b;
  const double chi2_nu = Eigen::Index(n) > m ? whitened.squaredNorm() / double(Eigen::Index(n) - m) : NAN;
  law.covariance = M * *unscaled * M.transpose() * chi2_nu;
  double sum2 = 0.0;  // the residuals K* − K*(I, q6) are the whitened ones times s̃
  for (std::size_t i = 0; i < n; ++i) sum2 += std::pow(whitened[Eigen::Index(i)] * s[i], 2);
  law.rms = std::sqrt(sum2 / double(n));
  law.n_bins = n;
  return law;
}

}  // namespace granflow::fitting
