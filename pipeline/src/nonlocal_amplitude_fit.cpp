#include "granflow/pipeline/nonlocal_amplitude_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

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

// r_b(ln A) of one profile and its derivative (see the header); counts the evaluations.
class TailResidual : public ceres::CostFunction {
 public:
  TailResidual(const TailToFit& tail, int& evaluations, const std::function<void(const std::string&)>& progress)
      : tail_(tail), evaluations_(evaluations), progress_(progress) {
    set_num_residuals(static_cast<int>(tail.bins.size()));
    mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double log_A = parameters[0][0];
    if (!residuals_at(log_A, residuals)) return false;
    if (jacobians && jacobians[0]) {
      // central difference in ln A: dr/d ln A = (r(ln A + h) − r(ln A − h)) / 2h
      std::vector<double> up(tail_.bins.size()), down(tail_.bins.size());
      if (!residuals_at(log_A + kDifferenceStep, up.data()) || !residuals_at(log_A - kDifferenceStep, down.data()))
        return false;
      for (std::size_t b = 0; b < up.size(); ++b) jacobians[0][b] = (up[b] - down[b]) / (2.0 * kDifferenceStep);
    }
    return true;
  }

 private:
  // r_b at A = e^{ln A}; false where A is outside its range or the scene has no steady state there.
  bool residuals_at(double log_A, double* residuals) const {
    const double A = std::exp(log_A);
    if (!(A >= kLowestAmplitude && A <= kHighestAmplitude)) return false;
    ++evaluations_;
    try {
      const io::Field field = tail_.predictions.at(A).field;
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
      char line[200];
      std::snprintf(line, sizeof line, "nonlocal amplitude: evaluation %d, A = %.4f, %s: RMS ln(v_c/v_DEM) %.3f",
                    evaluations_, A, std::filesystem::path(tail_.source).stem().c_str(),
                    std::sqrt(s2 / double(tail_.bins.size())));
      progress_(line);
    }
    return true;
  }

  const TailToFit& tail_;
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

  // The fit: one residual block per profile, A shared.
  NonlocalAmplitudeFit fit;
  double log_A = std::log(fitting::kGlassBeadAmplitude);
  ceres::Problem problem;
  for (const auto& tail : tails)
    problem.AddResidualBlock(new TailResidual(*tail, fit.evaluations, progress), nullptr, &log_A);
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

  // Residuals and Jacobian ∂r/∂ln A at A, then σ_A = A σ_lnA from the scatter and the bins' correlation.
  const double A = std::exp(log_A);
  std::vector<double> r;
  ceres::CRSMatrix J;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, &r, nullptr, &J);
  double jtj = 0.0;
  for (double v : J.values) jtj += v * v;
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
  fit.amplitude.value = A;
  fit.amplitude.form = form.form;
  fit.amplitude.base = form.base;
  fit.amplitude.n_points = static_cast<long>(r.size());
  fit.amplitude.effective_points = n * (1.0 - fit.correlation) / (1.0 + fit.correlation);
  fit.amplitude.rms_log_velocity = std::sqrt(squares / n);
  const double s2 = squares / (n - 1.0);
  fit.amplitude.standard_error =
      jtj > 0.0 && n > 1.0 ? A * std::sqrt(s2 / jtj * n / fit.amplitude.effective_points) : std::nan("");
  return fit;
}

}  // namespace granflow::pipeline
