#include "granflow/fitting/rheology_fit.hpp"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "granflow/io/error.hpp"
#include "initial_guess.hpp"

namespace granflow::fitting {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// θ, the parameters Ceres sees, per state: μm is replaced by Δ = μm − μs > 0.
enum Theta { kMuS, kDelta, kI0, kPhiMax, kA, kB, kThetaSize };

// Index of p (kParameters order) in θ; μm maps to Δ, the rest one to one.
int theta_index(Parameter p) { return static_cast<int>(p); }

bool is_friction_parameter(int k) { return k < kPhiMax; }

// Ceres' autodiff keeps up to 56 residual Jets of size 3 on the stack; larger blocks allocate.
constexpr int kResidualsPerBlock = 48;

// μ residuals of a run of bins: r_i = (μ_i − μ(I_i; μs, μs + Δ, I0)) / s_i.
struct FrictionResiduals {
  const WeightedPoint* points;
  int count;
  template <class T>
  bool operator()(const T* mu_s, const T* delta, const T* I0, T* r) const {
    const T mu_m = mu_s[0] + delta[0];
    for (int i = 0; i < count; ++i)
      r[i] = (points[i].value - friction_coefficient(points[i].I, mu_s[0], mu_m, I0[0])) / points[i].sigma;
    return true;
  }
};

// φ residuals of a run of bins: r_i = (φ_i − (φmax − a I_i^b)) / s_i.
struct VolumeFractionResiduals {
  const WeightedPoint* points;
  int count;
  template <class T>
  bool operator()(const T* phi_max, const T* a, const T* b, T* r) const {
    for (int i = 0; i < count; ++i)
      r[i] = (points[i].value - volume_fraction(points[i].I, phi_max[0], a[0], b[0])) / points[i].sigma;
    return true;
  }
};

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Weighted points of one law; s = max(std, floor), or 1 if no bin has a std.
std::vector<WeightedPoint> weighted_points(const FitGroup& group, double FitBin::*value,
                                           std::optional<double> FitBin::*spread, double floor, const char* law) {
  std::size_t with_std = 0;
  for (const FitBin& b : group.bins) with_std += (b.*spread).has_value();
  if (with_std != 0 && with_std != group.bins.size())
    throw Error(group.name + ": " + std::to_string(with_std) + " of " + std::to_string(group.bins.size()) +
                " bins have " + law + "_std and the others do not; fit inputs with and without it separately");
  std::vector<WeightedPoint> points;
  points.reserve(group.bins.size());
  for (const FitBin& b : group.bins)
    points.push_back({b.I, b.*value, with_std ? std::max(*(b.*spread), floor) : 1.0});
  return points;
}

void check_group(const FitGroup& g, const FitOptions& options) {
  if (g.bins.size() < options.min_points)
    throw Error(g.name + ": " + std::to_string(g.bins.size()) + " bins selected, a fit needs at least " +
                std::to_string(options.min_points) + " (three parameters per law and a degree of freedom)");
  for (const FitBin& b : g.bins) {
    for (auto [name, v] : {std::pair{"I", b.I}, {"mu", b.mu}, {"phi", b.phi}, {"q6", b.q6}}) {
      if (!std::isfinite(v)) throw Error(b.origin + ": " + name + " = " + number(v) + " is not finite");
      if (v < 0.0) throw Error(b.origin + ": " + name + " = " + number(v) + " is negative");
    }
    if (!(b.I > 0.0)) throw Error(b.origin + ": I = 0; the fit needs I > 0 (set an I floor above 0)");
  }
  // Distinct values of I, counted up to three: the smallest, the largest, and one in between.
  auto [lo, hi] = std::minmax_element(g.bins.begin(), g.bins.end(),
                                      [](const FitBin& a, const FitBin& b) { return a.I < b.I; });
  if (lo->I == hi->I)
    throw Error(g.name + ": all " + std::to_string(g.bins.size()) + " bins have the same I = " + number(lo->I) +
                "; mu(I) and phi(I) need a range of I");
  const bool third = std::any_of(g.bins.begin(), g.bins.end(), [&](const FitBin& b) { return b.I != lo->I && b.I != hi->I; });
  if (!third) throw Error(g.name + ": only 2 distinct values of I; mu(I) and phi(I) have three parameters each");
}

struct Bounds {
  double lower, upper;
};
Bounds theta_bounds(int k) {
  const double inf = std::numeric_limits<double>::infinity();
  if (k == kPhiMax) return {kBoundMargin, 0.75 - kBoundMargin};  // 0 < φmax < 0.75
  return {kBoundMargin, inf};                                     // μs, Δ, I0, a, b > 0
}

// The parameter of p that sits on the bound when θ_k does (Δ on its bound is μm = μs).
Parameter bound_parameter(int k) { return kParameters[static_cast<std::size_t>(k)]; }

std::unique_ptr<ceres::LossFunction> make_loss(const FitOptions& o) {
  switch (o.robust) {
    case RobustLoss::none: return nullptr;
    case RobustLoss::huber: return std::make_unique<ceres::HuberLoss>(o.robust_scale > 0 ? o.robust_scale : 1.345);
    case RobustLoss::cauchy: return std::make_unique<ceres::CauchyLoss>(o.robust_scale > 0 ? o.robust_scale : 2.385);
  }
  return nullptr;
}

// One Ceres problem over the given groups; shared parameters are one block for all of them.
std::vector<StateFit> fit_together(const std::vector<const FitGroup*>& group_list, const FitOptions& options) {
  auto group = [&](std::size_t g) -> const FitGroup& { return *group_list[g]; };
  const std::size_t n_groups = group_list.size();
  std::vector<std::vector<WeightedPoint>> mu_points(n_groups), phi_points(n_groups);
  std::vector<std::array<double, kThetaSize>> theta(n_groups);
  for (std::size_t g = 0; g < n_groups; ++g) {
    check_group(group(g), options);
    mu_points[g] = weighted_points(group(g), &FitBin::mu, &FitBin::mu_std, options.mu_std_floor, "mu");
    phi_points[g] = weighted_points(group(g), &FitBin::phi, &FitBin::phi_std, options.phi_std_floor, "phi");
    std::array<double, 3> m = friction_initial_guess(mu_points[g]);
    std::array<double, 3> f = volume_fraction_initial_guess(phi_points[g]);
    theta[g] = {m[0], m[1], m[2], f[0], f[1], f[2]};
  }
  // Block pointers: a shared θ_k of every group lives in group 0's slot, started at the mean.
  std::vector<std::array<double*, kThetaSize>> block(n_groups);
  std::array<bool, kThetaSize> shared{};
  for (Parameter p : options.shared) shared[static_cast<std::size_t>(theta_index(p))] = true;
  for (int k = 0; k < kThetaSize; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (shared[ku]) {
      double sum = 0.0;
      for (std::size_t g = 0; g < n_groups; ++g) sum += theta[g][ku];
      theta[0][ku] = sum / static_cast<double>(n_groups);
    }
    for (std::size_t g = 0; g < n_groups; ++g) block[g][ku] = shared[ku] ? &theta[0][ku] : &theta[g][ku];
  }

  std::unique_ptr<ceres::LossFunction> loss = make_loss(options);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // one loss, owned here
  ceres::Problem problem(problem_options);
  // Residual blocks of kResidualsPerBlock bins (their Jets stay on the stack in Ceres' autodiff);
  // with a robust loss every residual is its own block, as the loss acts on a block's squared norm.
  std::vector<ceres::ResidualBlockId> mu_blocks, phi_blocks;
  for (std::size_t g = 0; g < n_groups; ++g) {
    const int n = static_cast<int>(mu_points[g].size());
    for (int start = 0; start < n;) {
      const int run = loss ? 1 : std::min(kResidualsPerBlock, n - start);
      using Mu = ceres::AutoDiffCostFunction<FrictionResiduals, ceres::DYNAMIC, 1, 1, 1>;
      using Phi = ceres::AutoDiffCostFunction<VolumeFractionResiduals, ceres::DYNAMIC, 1, 1, 1>;
      mu_blocks.push_back(problem.AddResidualBlock(
          new Mu(new FrictionResiduals{mu_points[g].data() + start, run}, run), loss.get(), block[g][kMuS],
          block[g][kDelta], block[g][kI0]));
      phi_blocks.push_back(problem.AddResidualBlock(
          new Phi(new VolumeFractionResiduals{phi_points[g].data() + start, run}, run), loss.get(),
          block[g][kPhiMax], block[g][kA], block[g][kB]));
      start += run;
    }
  }
  std::vector<double*> unique_blocks;
  std::vector<int> unique_theta;  // θ index of each unique block
  for (std::size_t g = 0; g < n_groups; ++g)
    for (int k = 0; k < kThetaSize; ++k) {
      double* ptr = block[g][static_cast<std::size_t>(k)];
      if (std::find(unique_blocks.begin(), unique_blocks.end(), ptr) != unique_blocks.end()) continue;
      unique_blocks.push_back(ptr);
      unique_theta.push_back(k);
      const Bounds bounds = theta_bounds(k);
      problem.SetParameterLowerBound(ptr, 0, bounds.lower);
      if (std::isfinite(bounds.upper)) problem.SetParameterUpperBound(ptr, 0, bounds.upper);
    }

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // JᵀJ is 3×3 to 12×12
  solver_options.max_num_iterations = options.max_iterations;
  // Tight tolerances: noise-free data must be recovered to 1e-8 relative (rheology_fit_test).
  solver_options.function_tolerance = 1e-15;
  solver_options.gradient_tolerance = 1e-16;
  solver_options.parameter_tolerance = 1e-14;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  std::string names;
  for (const FitGroup* g : group_list) names += (names.empty() ? "" : " + ") + g->name;
  if (summary.termination_type != ceres::CONVERGENCE)
    throw Error(names + ": the fit did not converge (" + summary.message + ")", ErrorKind::no_solution);
  for (double* ptr : unique_blocks)
    if (!std::isfinite(*ptr)) throw Error(names + ": the fit produced a non-finite parameter", ErrorKind::no_solution);

  // Parameters on a bound are held fixed for the covariance.
  std::vector<const double*> free_blocks;
  std::vector<bool> on_bound(unique_blocks.size());
  int free_mu = 0, free_phi = 0;
  for (std::size_t u = 0; u < unique_blocks.size(); ++u) {
    const Bounds bounds = theta_bounds(unique_theta[u]);
    const double v = *unique_blocks[u];
    on_bound[u] = v <= bounds.lower * (1 + 1e-6) || v >= bounds.upper - 1e-6 * kBoundMargin;
    if (on_bound[u]) {
      problem.SetParameterBlockConstant(unique_blocks[u]);
    } else {
      free_blocks.push_back(unique_blocks[u]);
      (is_friction_parameter(unique_theta[u]) ? free_mu : free_phi) += 1;
    }
  }

  // Reduced chi-square of each law over the problem: χ²_ν = Σ r² / (n − p_free) = 2 cost / ν
  // (with a robust loss, Σ ρ(r²) in place of Σ r²).
  auto law_chi_square = [&](const std::vector<ceres::ResidualBlockId>& ids, int free, std::size_t n) {
    ceres::Problem::EvaluateOptions evaluate;
    evaluate.residual_blocks = ids;
    double cost = 0.0;
    problem.Evaluate(evaluate, &cost, nullptr, nullptr, nullptr);
    const double dof = static_cast<double>(n) - free;
    return dof > 0 ? 2.0 * cost / dof : kNaN;
  };
  std::size_t n_total = 0;
  for (const FitGroup* g : group_list) n_total += g->bins.size();
  const double chi2_mu = law_chi_square(mu_blocks, free_mu, n_total);
  const double chi2_phi = law_chi_square(phi_blocks, free_phi, n_total);

  ceres::Covariance::Options covariance_options;
  // SuiteSparseQR of the whitened Jacobian: C = (JᵀJ)⁻¹ = R⁻¹R⁻ᵀ; a numerically rank-deficient J
  // (a parameter the data do not determine) makes Compute fail rather than return garbage.
  // (DENSE_SVD gives the same C; it made a 5000-bin fit 2.4 times slower.)
  covariance_options.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(covariance_options);
  const std::size_t m = free_blocks.size();
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> C(m, m);
  const bool covariance_ok = m > 0 && covariance.Compute(free_blocks, &problem) &&
                             covariance.GetCovarianceMatrix(free_blocks, C.data());

  std::vector<StateFit> fits(n_groups);
  for (std::size_t g = 0; g < n_groups; ++g) {
    StateFit& fit = fits[g];
    const FitGroup& current = group(g);
    const std::array<double*, kThetaSize>& t = block[g];
    fit.name = current.name;
    double q6_sum = 0.0;
    for (const FitBin& b : current.bins) q6_sum += b.q6;
    fit.parameters = {q6_sum / static_cast<double>(current.bins.size()),
                      *t[kMuS],    *t[kMuS] + *t[kDelta], *t[kI0], *t[kPhiMax], *t[kA], *t[kB]};
    fit.n_points = current.bins.size();
    fit.iterations = static_cast<int>(summary.iterations.size());
    fit.reduced_chi_square_mu = chi2_mu;
    fit.reduced_chi_square_phi = chi2_phi;
    for (Parameter p : options.shared) fit.shared.push_back(p);

    // RMS residuals: whitened (μ and φ together) and absolute per law.
    double w2 = 0.0, mu2 = 0.0, phi2 = 0.0;
    const RheologyParameters& q = fit.parameters;
    for (std::size_t i = 0; i < current.bins.size(); ++i) {
      const double dmu = mu_points[g][i].value - friction_coefficient(mu_points[g][i].I, q.mu_s, q.mu_m, q.I0);
      const double dphi = phi_points[g][i].value - volume_fraction(phi_points[g][i].I, q.phi_max, q.a, q.b);
      mu2 += dmu * dmu, phi2 += dphi * dphi;
      w2 += std::pow(dmu / mu_points[g][i].sigma, 2) + std::pow(dphi / phi_points[g][i].sigma, 2);
    }
    const double n = static_cast<double>(current.bins.size());
    fit.rms = std::sqrt(w2 / (2 * n)), fit.rms_mu = std::sqrt(mu2 / n), fit.rms_phi = std::sqrt(phi2 / n);

    // Covariance of θ for this group (zero where a parameter is fixed on its bound), then of p.
    std::array<int, kThetaSize> index;  // into C, −1 if on the bound
    for (int k = 0; k < kThetaSize; ++k) {
      const auto u = static_cast<std::size_t>(std::find(unique_blocks.begin(), unique_blocks.end(), t[static_cast<std::size_t>(k)]) - unique_blocks.begin());
      auto f = std::find(free_blocks.begin(), free_blocks.end(), t[static_cast<std::size_t>(k)]);
      index[static_cast<std::size_t>(k)] = f == free_blocks.end() ? -1 : static_cast<int>(f - free_blocks.begin());
      if (on_bound[u]) fit.at_bound.push_back(bound_parameter(k));
    }
    fit.covariance_available = covariance_ok;
    fit.covariance.setConstant(kNaN);
    fit.correlation.setConstant(kNaN);
    fit.standard_error.fill(kNaN);
    if (!covariance_ok) {
      fit.covariance_note = m == 0 ? "every parameter is on a bound"
                                   : "ceres::Covariance failed: the Jacobian is rank deficient (a parameter is not "
                                     "determined by the data)";
      continue;
    }
    Eigen::Matrix<double, 6, 6> C_theta = Eigen::Matrix<double, 6, 6>::Zero();
    for (int i = 0; i < kThetaSize; ++i)
      for (int j = 0; j < kThetaSize; ++j)
        if (index[static_cast<std::size_t>(i)] >= 0 && index[static_cast<std::size_t>(j)] >= 0)
          C_theta(i, j) = C(index[static_cast<std::size_t>(i)], index[static_cast<std::size_t>(j)]);
    // p = T θ: μm = μs + Δ, the others unchanged.
    Eigen::Matrix<double, 6, 6> T = Eigen::Matrix<double, 6, 6>::Identity();
    T(theta_index(Parameter::mu_m), kMuS) = 1.0;
    Eigen::Matrix<double, 6, 6> C_p = T * C_theta * T.transpose();
    if (options.covariance == CovarianceScaling::reduced_chi_square) {
      // C ← χ²_ν C per law (block diagonal: μ parameters do not couple to φ parameters).
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
          C_p(i, j) *= std::sqrt((is_friction_parameter(i) ? chi2_mu : chi2_phi) *
                                 (is_friction_parameter(j) ? chi2_mu : chi2_phi));
    }
    std::array<bool, 6> unknown{};
    for (Parameter p : fit.at_bound) unknown[static_cast<std::size_t>(p)] = true;
    for (int i = 0; i < 6; ++i) {
      if (unknown[static_cast<std::size_t>(i)]) continue;
      fit.standard_error[static_cast<std::size_t>(i)] = std::sqrt(C_p(i, i));
      for (int j = 0; j < 6; ++j) {
        if (unknown[static_cast<std::size_t>(j)]) continue;
        fit.covariance(i, j) = C_p(i, j);
        fit.correlation(i, j) = C_p(i, j) / std::sqrt(C_p(i, i) * C_p(j, j));
      }
    }
  }
  return fits;
}

}  // namespace

const char* parameter_name(Parameter p) {
  switch (p) {
    case Parameter::mu_s: return "mu_s";
    case Parameter::mu_m: return "mu_m";
    case Parameter::I0: return "I0";
    case Parameter::phi_max: return "phi_max";
    case Parameter::a: return "a";
    case Parameter::b: return "b";
  }
  return "?";
}

double value_of(const RheologyParameters& p, Parameter which) {
  switch (which) {
    case Parameter::mu_s: return p.mu_s;
    case Parameter::mu_m: return p.mu_m;
    case Parameter::I0: return p.I0;
    case Parameter::phi_max: return p.phi_max;
    case Parameter::a: return p.a;
    case Parameter::b: return p.b;
  }
  return kNaN;
}

std::set<Parameter> parse_shared_parameters(const std::string& list) {
  std::set<Parameter> shared;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    if (name.empty()) continue;
    if (name == "mu_m")
      throw Error("--share: mu_m cannot be shared (it is fitted as mu_s + delta per state); share mu_s, I0, phi_max, a or b");
    bool found = false;
    for (Parameter p : kParameters)
      if (name == parameter_name(p)) shared.insert(p), found = true;
    if (!found) throw Error("--share: unknown parameter '" + name + "' (choose from mu_s, I0, phi_max, a, b)");
  }
  return shared;
}

RobustLoss parse_robust_loss(const std::string& name) {
  if (name == "none" || name.empty()) return RobustLoss::none;
  if (name == "huber") return RobustLoss::huber;
  if (name == "cauchy") return RobustLoss::cauchy;
  throw Error("--robust: unknown loss '" + name + "' (choose none, huber or cauchy)");
}

CovarianceScaling parse_covariance_scaling(const std::string& name) {
  if (name == "scaled") return CovarianceScaling::reduced_chi_square;
  if (name == "absolute") return CovarianceScaling::absolute;
  throw Error("--covariance: unknown scaling '" + name + "' (choose scaled or absolute)");
}

std::vector<StateFit> fit_rheology(const std::vector<FitGroup>& groups, const FitOptions& options) {
  if (groups.empty()) throw Error("fit: no groups to fit");
  if (!(options.mu_std_floor > 0.0) || !(options.phi_std_floor > 0.0))
    throw Error("fit: the std floors must be positive (they bound the weights 1/max(std, floor))");
  if (options.robust_scale < 0.0) throw Error("fit: the robust loss scale must not be negative");
  if (!options.shared.empty() && groups.size() > 1) {
    std::vector<const FitGroup*> all;
    for (const FitGroup& g : groups) all.push_back(&g);
    return fit_together(all, options);
  }
  FitOptions independent = options;
  independent.shared.clear();
  std::vector<StateFit> fits;
  for (const FitGroup& g : groups) fits.push_back(fit_together({&g}, independent).front());
  return fits;
}

void quiet_solver_logging() { FLAGS_minloglevel = google::GLOG_FATAL; }

RheologyFile make_rheology_file(const StateFit& disordered, const StateFit& ordered) {
  RheologyFile file;
  file.rheology.disordered = disordered.parameters;
  file.rheology.ordered = ordered.parameters;
  auto summary = [](const StateFit& fit) {
    StateFitSummary s;
    for (std::size_t i = 0; i < kParameters.size(); ++i) {
      s.correlation_parameters.push_back(parameter_name(kParameters[i]));
      if (std::isfinite(fit.standard_error[i])) s.standard_error[parameter_name(kParameters[i])] = fit.standard_error[i];
      std::vector<double> row;
      for (std::size_t j = 0; j < kParameters.size(); ++j)
        row.push_back(fit.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
      s.correlation.push_back(row);
    }
    s.n_points = static_cast<long>(fit.n_points);
    s.rms = fit.rms;
    s.rms_mu = fit.rms_mu;
    s.rms_phi = fit.rms_phi;
    for (Parameter p : fit.at_bound) s.at_bound.push_back(parameter_name(p));
    for (Parameter p : fit.shared) s.shared.push_back(parameter_name(p));
    return s;
  };
  file.disordered_fit = summary(disordered);
  file.ordered_fit = summary(ordered);
  return file;
}

}  // namespace granflow::fitting
