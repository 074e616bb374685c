#include "granflow/continuum/continuation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granflow/continuum/anderson_acceleration.hpp"
#include "granflow/continuum/cvode_transient_solver.hpp"
#include "granflow/continuum/kinsol_steady_solver.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum {
namespace {

void note_method(SolverStats& stats, const std::string& used) {
  if (stats.method.empty()) stats.method = used;
  else if (stats.method.find(used) == std::string::npos) stats.method += "+" + used;
}

// The steady state at frozen φ and ε by the chosen method.
void steady_solve(const MomentumBalance& problem, Eigen::VectorXd& u, const ContinuationOptions& options,
                  SolverStats& stats, std::unique_ptr<KinsolSteadySolver>& newton) {
  SteadyTolerance tolerance{options.tolerance, 200};
  if (!newton || &newton->problem() != &problem) newton = std::make_unique<KinsolSteadySolver>(problem);
  if (options.method != io::SolverMethod::cvode) {
    if (newton->solve(u, tolerance, stats)) {
      note_method(stats, "kinsol");
      return;
    }
    if (options.method == io::SolverMethod::kinsol) {
      std::ostringstream s;
      s << "no steady state found: KINSOL Newton did not converge at regularisation " << problem.epsilon()
        << " (try [continuum] method = \"auto\" or \"cvode\")";
      throw Error(s.str(), ErrorKind::no_solution);
    }
  }
  // CVODE: the pseudo-transient route (the fallback of "auto"), then a Newton polish.
  Eigen::VectorXd v = u;
  bool reached = cvode_steady_solve(problem, v, tolerance, stats);
  note_method(stats, "cvode");
  if (reached) {
    u = v;
    return;
  }
  if (options.method == io::SolverMethod::automatic && newton->solve(v, tolerance, stats)) {
    u = v;
    return;
  }
  std::ostringstream s;
  s << "no steady state found: neither Newton nor time integration reached a steady flow at regularisation "
    << problem.epsilon() << " (" << stats.last_failure << ")";
  throw Error(s.str(), ErrorKind::no_solution);
}

}  // namespace

ContinuationOptions newton_first(const ContinuationOptions& options) {
  ContinuationOptions newton = options;
  if (options.method == io::SolverMethod::automatic) newton.method = io::SolverMethod::kinsol;
  return newton;
}

double solid_flow_rate(const MomentumBalance& problem, const Eigen::VectorXd& u) {
  const auto& g = problem.grid();
  double q = 0.0;
  for (int j = 0; j < g.ny(); ++j)
    for (int k = 0; k < g.nz(); ++k) q += problem.phi()[g.index(j, k)] * u[g.index(j, k)] * g.dy(j) * g.dz(k);
  return q;
}

void solve_at_frozen_phi(MomentumBalance& problem, Eigen::VectorXd& u, const ContinuationOptions& options,
                         SolverStats& stats, std::unique_ptr<KinsolSteadySolver>* newton) {
  std::unique_ptr<KinsolSteadySolver> own;
  steady_solve(problem, u, options, stats, newton ? *newton : own);
}

// φ = G(φ), G the φ(I) of the flow solved at φ, by Anderson acceleration (anderson_acceleration.hpp,
// undamped, depth 3): the plain update converges linearly at a rate that nears 1 where φ(I) is
// steep and the flow depends strongly on φ (0.91 per update on some fits, past 50 updates), the
// accelerated one in a few. An accelerated φ is kept within [0, φmax] of each cell's law; one the
// flow cannot be solved at (Newton and the fallback fail) is replaced by the plain update, and the
// history restarted.
void solve_level(MomentumBalance& problem, Eigen::VectorXd& u, const ContinuationOptions& options,
                 SolverStats& stats, std::unique_ptr<KinsolSteadySolver>* newton) {
  constexpr int kPhiAccelerationDepth = 3;
  std::unique_ptr<KinsolSteadySolver> own;
  std::unique_ptr<KinsolSteadySolver>& solver = newton ? *newton : own;
  AndersonAcceleration acceleration(kPhiAccelerationDepth, 1.0);
  Eigen::VectorXd plain, u_last;  // the last plain update and the flow it came from
  for (int iteration = 0; iteration < options.max_phi_iterations; ++iteration) {
    try {
      steady_solve(problem, u, options, stats, solver);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::no_solution || plain.size() == 0 || !acceleration.restart()) throw;
      u = u_last;
      problem.set_phi(plain);
      steady_solve(problem, u, options, stats, solver);
    }
    ++stats.phi_iterations;
    Eigen::VectorXd phi = problem.phi_from_flow(u.data());
    double change = (phi - problem.phi()).cwiseAbs().maxCoeff();
    if (change <= options.tolerance) return;  // φ(I) and P consistent with u
    plain = phi;
    u_last = u;
    Eigen::VectorXd next = acceleration.next(problem.phi(), phi - problem.phi());
    for (int c = 0; c < next.size(); ++c) next[c] = std::clamp(next[c], 0.0, problem.spec().cell_laws[c].phi(0.0));
    problem.set_phi(next);
  }
  std::ostringstream s;
  s << "no steady state found: φ(I) and the pressure did not settle in " << options.max_phi_iterations
    << " updates";
  throw Error(s.str(), ErrorKind::no_solution);
}

ContinuationResult solve_with_continuation(MomentumBalance& problem, Eigen::VectorXd& u,
                                           const ContinuationOptions& options,
                                           std::unique_ptr<KinsolSteadySolver>* newton) {
  std::unique_ptr<KinsolSteadySolver> own;
  std::unique_ptr<KinsolSteadySolver>& solver = newton ? *newton : own;
  ContinuationResult result;
  const double target = options.regularisation > 0.0 ? options.regularisation : options.epsilon_min;
  // Step control (continuation.hpp): Newton alone on shorter steps, then the method's fallback.
  constexpr double kFullStep = 10.0;
  constexpr int kStepHalvings = 3;
  const ContinuationOptions newton_only = newton_first(options);
  double epsilon = std::max(options.epsilon_start, target);
  double previous_q = 0.0, step = kFullStep;
  int halvings = 0;
  for (int level = 0;;) {
    problem.set_regularisation(epsilon, epsilon * problem.spec().d);  // δ = ε d
    Eigen::VectorXd u_kept = u, phi_kept = problem.phi();
    // CVODE alone cannot follow the regularised Coulomb wall and yield below some ε in 2D (the
    // right-hand side turns non-smooth on the scale δ and its steps collapse): it gets one try.
    const bool last_try = level == 0 || halvings == kStepHalvings || options.method == io::SolverMethod::cvode;
    try {
      solve_level(problem, u, last_try ? options : newton_only, result.stats, &solver);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::no_solution || level == 0) throw;
      u = u_kept;
      problem.set_phi(phi_kept);
      const double reached = result.epsilon;
      if (!last_try) {
        ++halvings;
        step = std::sqrt(step);
        epsilon = std::max(reached / step, target);
        continue;
      }
      if (level < 2) throw;
      problem.set_regularisation(reached, reached * problem.spec().d);
      result.regularisation_limited_by = result.stats.last_failure;
      break;
    }
    ++result.stats.continuation_steps;
    const double taken = level > 0 ? result.epsilon / epsilon : kFullStep;  // ε_prev/ε of this step
    double q = solid_flow_rate(problem, u);
    result.epsilon = epsilon;
    result.flow_rate = q;
    if (level > 0) result.flow_rate_change = std::abs(q - previous_q) / std::max(std::abs(q), 1e-300);
    if (options.progress) {
      std::ostringstream s;
      s << "regularisation " << epsilon << ": flow rate " << q;
      if (level > 0) s << " (relative change " << result.flow_rate_change << ")";
      options.progress(s.str());
    }
    previous_q = q;
    // Settled: the flow rate changes by less than the tolerance per decade of ε. A change linear in
    // ε is, over a step ε_prev/ε = f, (1 − 1/f)/(1 − 1/10) of a decade's: scaled back to a decade.
    const double per_decade = result.flow_rate_change * (1.0 - 1.0 / kFullStep) / (1.0 - 1.0 / taken);
    bool settled = options.regularisation == 0.0 && level > 0 && per_decade <= options.tolerance;
    if (settled || epsilon <= target * (1.0 + 1e-12)) break;
    ++level;
    halvings = 0;
    step = std::min(kFullStep, step * step);  // a shortened step grows back towards a decade
    epsilon = std::max(epsilon / step, target);
  }
  return result;
}

}  // namespace granflow::continuum
