#include "granflow/continuum/nonlocal_fluidity.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granflow/continuum/anderson_acceleration.hpp"
#include "granflow/continuum/screened_poisson.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum {

Eigen::VectorXd local_fluidity(const Eigen::VectorXd& mu, const Eigen::VectorXd& P, const std::vector<LocalRheology>& laws,
                               double d, double rho_p) {
  Eigen::VectorXd g(mu.size());
  for (Eigen::Index c = 0; c < mu.size(); ++c) {
    const auto& p = laws[std::size_t(c)].p;
    if (!(mu[c] > p.mu_s) || !(P[c] > 0.0)) {
      g[c] = 0.0;
      continue;
    }
    const double m = std::min(mu[c], p.mu_m - 1e-6 * (p.mu_m - p.mu_s));
    const double I = p.I0 * (m - p.mu_s) / (p.mu_m - m);  // I(μ), the inverse of μ(I)
    g[c] = std::sqrt(P[c] / rho_p) / d * I / m;            // √(P/(ρp d²)) I(μ)/μ
  }
  return g;
}

Eigen::VectorXd squared_cooperative_scale(const std::vector<LocalRheology>& laws, const NonlocalModel& model, double d) {
  Eigen::VectorXd Ad2(Eigen::Index(laws.size()));
  for (std::size_t c = 0; c < laws.size(); ++c) {
    const double A = model.amplitude_at(laws[c].p.q6);
    Ad2[Eigen::Index(c)] = A * A * d * d;
  }
  return Ad2;
}

Eigen::VectorXd cooperativity(const Eigen::VectorXd& mu, const std::vector<LocalRheology>& laws,
                              const Eigen::VectorXd& Ad2) {
  Eigen::VectorXd kappa(mu.size());
  for (Eigen::Index c = 0; c < mu.size(); ++c)
    kappa[c] = std::abs(mu[c] - laws[std::size_t(c)].p.mu_s) / Ad2[c];  // 1/ξ²
  return kappa;
}

Eigen::VectorXd fluidity_saturation(const Eigen::VectorXd& mu, const Eigen::VectorXd& P,
                                    const std::vector<LocalRheology>& laws, double d, double rho_p) {
  Eigen::VectorXd c(mu.size());
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    const auto& p = laws[std::size_t(i)].p;
    const double m = std::min(mu[i], p.mu_m - 1e-6 * (p.mu_m - p.mu_s));
    c[i] = P[i] > 0.0 ? m * (p.mu_m - m) * std::sqrt(rho_p * d * d / P[i]) / p.I0 : 0.0;  // μ(μm − μ)√(ρp d²/P)/I0
  }
  return c;
}

FieldBoundaries fluidity_boundaries(const NonlocalModel& model) {
  const FieldBoundary no_flux{FieldBoundaryKind::neumann, 0.0};
  const FieldBoundary base =
      model.base == io::FluidityBase::no_fluidity ? FieldBoundary{FieldBoundaryKind::dirichlet, 0.0} : no_flux;
  return {base, no_flux, no_flux, no_flux};
}

Eigen::VectorXd fluidity_field(const MomentumBalance& problem, const Eigen::VectorXd& mu, const NonlocalModel& model,
                              const Eigen::VectorXd& g_old) {
  const double d = problem.spec().d, rho_p = problem.spec().rho_p;
  const std::vector<LocalRheology>& laws = problem.spec().cell_laws;
  const Eigen::VectorXd& P = problem.pressure().at_cells;
  const FieldBoundaries sides = fluidity_boundaries(model);
  if (model.is_local()) return local_fluidity(mu, P, laws, d, rho_p);  // ξ = 0: g = g_loc, both forms
  const Eigen::VectorXd Ad2 = squared_cooperative_scale(laws, model, d);
  if (model.form == io::NonlocalForm::steady) {
    const Eigen::VectorXd kappa = cooperativity(mu, laws, Ad2);
    if (!(kappa.maxCoeff() > 0.0))
      throw Error("nonlocal fluidity: the stress ratio equals μs everywhere; no screening length is finite",
                  ErrorKind::no_solution);
    return ScreenedPoisson(problem.grid(), kappa, sides).solve(local_fluidity(mu, P, laws, d, rho_p));
  }
  // dynamic: −A²d²∇²g + (c g_old + (μs − μ)⁺) g = (μ − μs)⁺ g_old, as −∇²g + κ (g − s) = 0
  // (A of each cell: the pointwise form divided by the cell's A²d²)
  const Eigen::VectorXd c = fluidity_saturation(mu, P, laws, d, rho_p);
  Eigen::VectorXd kappa(mu.size()), s(mu.size());
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    const double excess = mu[i] - laws[std::size_t(i)].p.mu_s;
    const double damping = c[i] * g_old[i] + std::max(-excess, 0.0);
    kappa[i] = damping > 0.0 ? damping / Ad2[i] : 1.0 / Ad2[i];  // a cell without load: screened, no source
    s[i] = damping > 0.0 ? std::max(excess, 0.0) * g_old[i] / damping : 0.0;
  }
  return ScreenedPoisson(problem.grid(), kappa, sides).solve(s);
}

NonlocalResult relax_to_nonlocal(MomentumBalance& problem, Eigen::VectorXd& u, const NonlocalModel& model,
                                 const ContinuationOptions& options, SolverStats& stats) {
  constexpr int kMaxIterations = 200;
  constexpr int kAccelerationDepth = 5;
  constexpr double kDamping = 0.5;
  constexpr double kStopped = 1e-9;  // the dynamic form's g fell this far below its start: at rest
  const double d = problem.spec().d, rho_p = problem.spec().rho_p;
  const std::vector<LocalRheology>& laws = problem.spec().cell_laws;
  const Eigen::VectorXd& P = problem.pressure().at_cells;
  std::unique_ptr<KinsolSteadySolver> solver;
  AndersonAcceleration acceleration(kAccelerationDepth, kDamping);
  NonlocalResult result;
  result.excess = Eigen::VectorXd::Zero(u.size());  // the local state: solved with Δ = 0
  double g_start = 0.0, last_change = HUGE_VAL;
  for (result.iterations = 1; result.iterations <= kMaxIterations; ++result.iterations) {
    // The flow's μ and P → its local fluidity, the fluidity it was solved with, g_flow = g_loc + Δ,
    // and the field's g (the dynamic form from g_flow, starting from the local fluidity).
    const Eigen::VectorXd mu = problem.cell_mean(u.data(), &FaceFlux::stress_ratio);
    const Eigen::VectorXd g_loc = local_fluidity(mu, P, laws, d, rho_p);
    const Eigen::VectorXd g_flow = g_loc + result.excess;
    if (result.iterations == 1) {
      g_start = g_loc.maxCoeff();
      if (!(g_start > 0.0)) throw Error("nonlocal fluidity: no cell flows (g = 0 everywhere)", ErrorKind::no_solution);
    }
    const Eigen::VectorXd g = fluidity_field(problem, mu, model, g_flow.cwiseMax(1e-12 * g_start));
    const double g_max = g.maxCoeff();
    if (model.form == io::NonlocalForm::dynamic && !(g_max > kStopped * g_start)) {
      result.stopped = true;
      result.fluidity = Eigen::VectorXd::Zero(g.size());
      result.excess = Eigen::VectorXd::Zero(g.size());
      return result;
    }
    if (!(g_max > 0.0)) throw Error("nonlocal fluidity: no cell flows (g = 0 everywhere)", ErrorKind::no_solution);
    // Settled when the field's g is the one the flow was solved with. The local state is the fixed
    // point where the field returns g_loc (A = 0, or a nonlocal correction below the tolerance):
    // it is returned as it is, bit for bit.
    result.fluidity = g;
    result.change = (g - g_flow).cwiseAbs().maxCoeff() / g_max;
    if (result.change < options.tolerance) return result;
    // The next excess: the damped iteration Δ ← Δ + ω (g − g_flow), ω = 1/2, Anderson-accelerated
    // (depth 5), restarted where the change grew. Near yield g_loc(μ) is steep and a more fluid
    // cell carries less stress, which lowers g_loc again: undamped, the plain iteration contracts
    // by ≈ 0.83 per pass on the shipped scenes and by 0.97 on some, and the undamped accelerated
    // one can diverge or stall. Then the flow with the new excess (nonlocal_flow_rule.hpp).
    if (result.change > last_change) acceleration.restart();
    last_change = result.change;
    const Eigen::VectorXd u_last = u, excess_last = result.excess;
    result.excess = acceleration.next(excess_last, g - g_flow);
    problem.set_excess_fluidity(result.excess);
    try {
      solve_at_frozen_phi(problem, u, options, stats, &solver);
    } catch (const Error& e) {
      // An accelerated excess the flow cannot take (Newton fails on it): the damped plain step
      // instead, from the last flow, and the acceleration restarted.
      if (e.kind() != ErrorKind::no_solution || !acceleration.restart()) throw;
      u = u_last;
      result.excess = excess_last + kDamping * (g - g_flow);
      problem.set_excess_fluidity(result.excess);
      solve_at_frozen_phi(problem, u, options, stats, &solver);
    }
  }
  std::ostringstream text;
  text << "nonlocal fluidity: the fixed point between the flow and g did not settle in " << kMaxIterations
       << " iterations (last relative change " << result.change << ")";
  throw Error(text.str(), ErrorKind::no_solution);
}

}  // namespace granflow::continuum
