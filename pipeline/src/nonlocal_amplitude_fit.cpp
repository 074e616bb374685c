#include "granflow/pipeline/nonlocal_amplitude_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include <Eigen/LU>

#include "granflow/continuum/bilinear_interpolation.hpp"
#include "granflow/continuum/prediction.hpp"
#include "granflow/continuum/validation.hpp"
#include "granflow/io/error.hpp"

namespace granflow::pipeline {
namespace {

constexpr double kLowestAmplitude = 0.02, kHighestAmplitude = 10.0;  // the scene key's range, 0 excluded
constexpr double kDifferenceStep = 1e-2;                             // in ln A, see the header

// One profile's creeping bins and the nonlocal predictions of its scene.
struct TailToFit {
  std::string source;
  const io::Profiles* profiles = nullptr;
  std::vector<CreepingBin> bins;
  continuum::NonlocalPredictions predictions;
};

// r_b(ln A) of one profile, or r_b(ln A_d, ln A_o), and the derivatives (see the header); counts
// the evaluations.
class TailResidual : public ceres::CostFunction {
 public:
  TailResidual(const TailToFit& tail, int parameters, int& evaluations,
               const std::function<void(const std::string&)>& progress)
      : tail_(tail), parameters_(parameters), evaluations_(evaluations), progress_(progress) {
    set_num_residuals(static_cast<int>(tail.bins.size()));
    mutable_parameter_block_sizes()->push_back(parameters);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    std::vector<double> log_A(parameters[0], parameters[0] + parameters_);
    if (!residuals_at(log_A, residuals)) return false;
    if (jacobians && jacobians[0]) {
      // central differences in ln A, ∂r/∂ ln A_j = (r(ln A_j + h) − r(ln A_j − h)) / 2h, row-major;
      // one-sided, (r(ln A_j ± h) − r)/h, where the other side has no steady state or leaves A's range
      const std::size_t n = tail_.bins.size();
      std::vector<double> up(n), down(n);
      for (int j = 0; j < parameters_; ++j) {
        std::vector<double> shifted = log_A;
        shifted[std::size_t(j)] = log_A[std::size_t(j)] + kDifferenceStep;
        const bool has_up = residuals_at(shifted, up.data());
        shifted[std::size_t(j)] = log_A[std::size_t(j)] - kDifferenceStep;
        const bool has_down = residuals_at(shifted, down.data());
        if (!has_up && !has_down) return false;
        const double* hi = has_up ? up.data() : residuals;
        const double* lo = has_down ? down.data() : residuals;
        const double step = (has_up && has_down ? 2.0 : 1.0) * kDifferenceStep;
        for (std::size_t b = 0; b < n; ++b)
          jacobians[0][b * std::size_t(parameters_) + std::size_t(j)] = (hi[b] - lo[b]) / step;
      }
    }
    return true;
  }

 private:
  // r_b at A = e^{ln A} (and A_o); false where an A is outside its range or the scene has no steady
  // state there.
  bool residuals_at(const std::vector<double>& log_A, double* residuals) const {
    const double A = std::exp(log_A[0]);
    const std::optional<double> A_o = parameters_ == 2 ? std::optional<double>(std::exp(log_A[1])) : std::nullopt;
    for (double a : {A, A_o.value_or(A)})
      if (!(a >= kLowestAmplitude && a <= kHighestAmplitude)) return false;
    ++evaluations_;
    try {
      const io::Field field = tail_.predictions.at(A, A_o).field;
      const io::Profiles& dem = *tail_.profiles;
      const io::SectionMap& vc = field.map("vx");
      const double floor = 1e-12 * std::max(vc.maxCoeff(), 1e-300);
      const io::SectionMap& vd = dem.field("vx");
      for (std::size_t b = 0; b < tail_.bins.size(); ++b) {
        const auto [i, k] = tail_.bins[b];
        const double v = continuum::bilinear_interpolation(field.y, field.z, vc, dem.y[i], dem.z[k]);
        residuals[b] = std::log(std::max(v, floor) / vd(i, k));  // r_b = ln(v_c / v_d)
      }
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::no_solution) throw;
      return false;  // no steady state at this A: Ceres steps back
    }
    if (progress_) {
      double s2 = 0.0;
      for (std::size_t b = 0; b < tail_.bins.size(); ++b) s2 += residuals[b] * residuals[b];
      char amplitudes[64];
      if (A_o)
        std::snprintf(amplitudes, sizeof amplitudes, "A_d = %.4f, A_o = %.4f", A, *A_o);
      else
        std::snprintf(amplitudes, sizeof amplitudes, "A = %.4f", A);
      char line[240];
      std::snprintf(line, sizeof line, "nonlocal amplitude: evaluation %d, %s, %s: RMS ln(v_c/v_DEM) %.3f", evaluations_,
                    amplitudes, std::filesystem::path(tail_.source).stem().c_str(),
                    std::sqrt(s2 / double(tail_.bins.size())));
      progress_(line);
    }
    return true;
  }

  const TailToFit& tail_;
  int parameters_;
  int& evaluations_;
  const std::function<void(const std::string&)>& progress_;
};

// ρ: the lag-1 correlation of the residuals of vertically adjacent creeping bins of one profile.
void add_lag_one_products(const std::vector<CreepingBin>& bins, const double* r, double& products, double& squares) {
  for (std::size_t b = 0; b < bins.size(); ++b) {
    squares += r[b] * r[b];
    for (std::size_t a = b; a-- > 0;) {  // the bin one row below in the same column, if creeping
      if (bins[a].i < bins[b].i - 1) break;
      if (bins[a].i == bins[b].i - 1 && bins[a].k == bins[b].k) products += r[a] * r[b];
    }
  }
}

}  // namespace

std::vector<CreepingBin> creeping_bins(const io::Profiles& profiles) {
  const io::SectionMap& vd = profiles.field("vx");
  const io::SectionMap& phi = profiles.field("phi");
  const io::SectionMap* sd = profiles.std.count("vx") ? &profiles.std.at("vx") : nullptr;
  const double sets = profiles.measured("sets", 1.0);
  std::vector<CreepingBin> bins;
  const double bed_top = continuum::dem_fixed_bed(profiles);
  const double d = profiles.scene.particles.diameter;
  if (!(bed_top >= kMinBedThickness * d)) return bins;  // no creeping tail
  const double window_bottom = bed_top - kTailWindow * d;
  double v_max = 0.0;
  for (Eigen::Index i = 0; i < vd.rows(); ++i)
    for (Eigen::Index k = 0; k < vd.cols(); ++k)
      if (phi(i, k) >= continuum::kMaterialVolumeFraction && std::isfinite(vd(i, k))) v_max = std::max(v_max, vd(i, k));
  for (Eigen::Index i = 0; i < vd.rows(); ++i) {
    if (profiles.y[i] < window_bottom) continue;
    for (Eigen::Index k = 0; k < vd.cols(); ++k) {
      const double v = vd(i, k);
      if (!(phi(i, k) >= continuum::kMaterialVolumeFraction) || !(v > 0.0)) continue;
      if (!(v < continuum::kFlowingVelocityFraction * v_max)) continue;  // flowing
      const double resolution = sd ? 2.0 * (*sd)(i, k) / std::sqrt(sets) : 0.0;
      if (!(v >= resolution)) continue;  // below the DEM's own noise
      bins.push_back({i, k});
    }
  }
  return bins;
}

std::optional<NonlocalAmplitudeFit> fit_nonlocal_amplitude(const std::vector<const io::Profiles*>& profiles,
                                                           const std::vector<std::string>& sources,
                                                           const fitting::RheologyFile& rheology,
                                                           const NonlocalFitForm& form,
                                                           const std::function<void(const std::string&)>& progress) {
  // The profiles with a creeping bed, each scene's local steady state solved once.
  std::vector<std::unique_ptr<TailToFit>> tails;
  for (std::size_t s = 0; s < profiles.size(); ++s) {
    std::vector<CreepingBin> bins = creeping_bins(*profiles[s]);
    if (bins.size() < kMinCreepingBins) continue;
    io::Scene particle_scene = profiles[s]->scene;
    particle_scene.continuum.nonlocal_form = form.form;
    particle_scene.continuum.fluidity_base = form.base;
    particle_scene.continuum.nonlocal_amplitude = fitting::kGlassBeadAmplitude;  // each evaluation sets its own
    const io::Scene scene = fitting::continuum_scene(rheology, particle_scene);
    tails.push_back(std::make_unique<TailToFit>(TailToFit{
        sources[s], profiles[s], std::move(bins),
        continuum::NonlocalPredictions(scene, rheology.rheology, continuum::q6_from_profile_map(*profiles[s]))}));
  }
  if (tails.empty()) return std::nullopt;

  // The fit: one residual block per profile, A (or A_d, A_o) shared.
  NonlocalAmplitudeFit fit;
  const int m = form.amplitude == fitting::AmplitudeOrderForm::linear_q6 ? 2 : 1;
  std::vector<double> log_A(std::size_t(m), std::log(fitting::kGlassBeadAmplitude));
  ceres::Problem problem;
  for (const auto& tail : tails)
    problem.AddResidualBlock(new TailResidual(*tail, m, fit.evaluations, progress), nullptr, log_A.data());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 30;
  // A to 10⁻³ relative, twenty times inside its standard error; the cost is known to about 10⁻⁶
  // (the fixed point's tolerance), so a smaller relative change is noise.
  options.parameter_tolerance = 1e-3;
  options.function_tolerance = 1e-5;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw Error("nonlocal amplitude fit: " + summary.message, ErrorKind::no_solution);

  // Residuals and Jacobian ∂r/∂ln A at the fit, then the covariance of ln A from the scatter and
  // the bins' correlation, σ_A = A σ_lnA.
  std::vector<double> r;
  ceres::CRSMatrix J;
  if (!problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, &r, nullptr, &J))
    throw Error("nonlocal amplitude fit: the tails cannot be evaluated at the fitted amplitude", ErrorKind::no_solution);
  Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(m, m);
  for (int row = 0; row < J.num_rows; ++row)
    for (int a = J.rows[std::size_t(row)]; a < J.rows[std::size_t(row) + 1]; ++a)
      for (int b = J.rows[std::size_t(row)]; b < J.rows[std::size_t(row) + 1]; ++b)
        jtj(J.cols[std::size_t(a)], J.cols[std::size_t(b)]) += J.values[std::size_t(a)] * J.values[std::size_t(b)];
  double products = 0.0, squares = 0.0;
  std::size_t offset = 0;
  for (const auto& tail : tails) {
    const std::size_t n = tail->bins.size();
    double s2 = 0.0;
    for (std::size_t b = 0; b < n; ++b) s2 += r[offset + b] * r[offset + b];
    fit.scene_rms.push_back(std::sqrt(s2 / double(n)));
    add_lag_one_products(tail->bins, r.data() + offset, products, squares);
    fit.amplitude.scenes.push_back(std::filesystem::path(tail->source).stem().string());
    offset += n;
  }
  const double n = double(r.size());
  fit.correlation = squares > 0.0 ? std::clamp(products / squares, 0.0, 0.95) : 0.0;
  fitting::NonlocalAmplitude& a = fit.amplitude;
  a.value = std::exp(log_A[0]);
  if (m == 2) a.ordered = std::exp(log_A[1]);
  a.form = form.form;
  a.base = form.base;
  a.n_points = static_cast<long>(r.size());
  a.effective_points = n * (1.0 - fit.correlation) / (1.0 + fit.correlation);
  a.rms_log_velocity = std::sqrt(squares / n);
  //   cov(ln A) = s² (JᵀJ)⁻¹ n/n_eff,   s² = Σ r²/(n − m)
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(jtj);
  if (n > double(m) && lu.isInvertible()) {
    const Eigen::MatrixXd covariance = squares / (n - double(m)) * lu.inverse() * (n / a.effective_points);
    a.standard_error = a.value * std::sqrt(covariance(0, 0));
    if (m == 2) {
      a.ordered_standard_error = *a.ordered * std::sqrt(covariance(1, 1));
      a.correlation = covariance(0, 1) / std::sqrt(covariance(0, 0) * covariance(1, 1));
    }
  }
  return fit;
}

}  // namespace granflow::pipeline
