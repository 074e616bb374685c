#pragma once
// The regularised steady state, driven towards the unregularised one. At each level ε of the yield
// regularisation (and δ = ε d of the wall's sign(u)) the steady momentum balance is solved with φ
// frozen, φ is updated from φ(I) and P from φ until φ stops changing, and the flow rate is
// recorded; ε is then divided by ten. With `regularisation` = 0 the continuation stops when the
// flow rate changes by less than the tolerance between two levels, so the last change is the
// answer's own regularisation error; a given `regularisation` is the final ε instead.
// Step control: a level Newton does not reach from the last one is retried in shorter steps
// (ε_prev/ε = √10, 10^¼, 10^⅛), then by the method's fallback; a shortened step grows back
// (squared) after each level reached, and its flow-rate change is scaled to a decade before the
// settling test. Past the first two levels a level no solver reaches leaves the last level
// reached as the answer, with the reason in regularisation_limited_by.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>

#include "granflow/continuum/kinsol_steady_solver.hpp"
#include "granflow/continuum/momentum_balance.hpp"
#include "granflow/continuum/solver_stats.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::continuum {

struct ContinuationOptions {
  io::SolverMethod method = io::SolverMethod::automatic;  // automatic: KINSOL, CVODE when Newton fails
  double tolerance = 1e-6;        // scaled residual of each solve; φ change; flow-rate change
  double epsilon_start = 1e-2;    // first ε, in units of √(g/d)
  double regularisation = 0.0;    // final ε; 0 = drive down until the flow rate settles
  double epsilon_min = 1e-9;
  int max_phi_iterations = 50;
  std::function<void(const std::string&)> progress;  // optional, one line per level
};

struct ContinuationResult {
  double epsilon = 0.0;             // final ε
  double flow_rate = 0.0;           // ∫∫ φ u dy dz on the solved grid
  double flow_rate_change = 0.0;    // |Q(ε_last) − Q(ε_previous)| / |Q(ε_last)|; 0 with one level
  std::string regularisation_limited_by;  // why ε could not be driven lower ("" if it could)
  SolverStats stats;
};

// The options with "auto" narrowed to its first method, Newton (KINSOL): how a shortened step,
// or a new height from the last one's state, is tried before the fallback.
ContinuationOptions newton_first(const ContinuationOptions& options);

// ∫∫ φ u dy dz over the problem's grid
double solid_flow_rate(const MomentumBalance& problem, const Eigen::VectorXd& u);

// u in: the initial guess; out: the solution. problem's φ and regularisation are left at the
// final state. Throws granflow::Error(no_solution) if no solver reaches a steady state.
// A KINSOL set-up for the problem (its Jacobian pattern and KLU analysis) may be passed in to be
// reused, and is created if null; a problem rebuilt in place on the same grid may reuse it.
ContinuationResult solve_with_continuation(MomentumBalance& problem, Eigen::VectorXd& u,
                                           const ContinuationOptions& options,
                                           std::unique_ptr<KinsolSteadySolver>* newton = nullptr);

// The steady state with φ (and P) as the problem holds them (the KINSOL set-up as above).
void solve_at_frozen_phi(MomentumBalance& problem, Eigen::VectorXd& u, const ContinuationOptions& options,
                         SolverStats& stats, std::unique_ptr<KinsolSteadySolver>* newton = nullptr);

// One level: the steady state at the problem's current ε with φ(I) converged, the φ update
// Anderson-accelerated (continuation.cpp; the KINSOL set-up as above).
void solve_level(MomentumBalance& problem, Eigen::VectorXd& u, const ContinuationOptions& options,
                 SolverStats& stats, std::unique_ptr<KinsolSteadySolver>* newton = nullptr);

}  // namespace granflow::continuum
