#pragma once
// The steady state of the momentum balance at frozen φ and regularisation: KINSOL Newton with a
// line search and the exact Jacobian of momentum_balance (banded LU or KLU).
#include <Eigen/Core>
#include <memory>

#include "granflow/continuum/momentum_balance.hpp"
#include "granflow/continuum/solver_stats.hpp"

namespace granflow::continuum {

// A KINSOL set-up for one problem (its grid and pattern), reused across solves while φ and the
// regularisation of the problem change: allocation is paid once per continuation.
class KinsolSteadySolver {
 public:
  explicit KinsolSteadySolver(const MomentumBalance& problem);
  ~KinsolSteadySolver();
  KinsolSteadySolver(const KinsolSteadySolver&) = delete;
  KinsolSteadySolver& operator=(const KinsolSteadySolver&) = delete;
  const MomentumBalance& problem() const;
  // As kinsol_steady_solve below.
  bool solve(Eigen::VectorXd& u, const SteadyTolerance& tolerance, SolverStats& stats);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Solves r(u) = 0 starting from u; returns whether the scaled residual met the tolerance (u then
// holds the solution; otherwise u is left unchanged). Throws granflow::Error on a SUNDIALS failure.
bool kinsol_steady_solve(const MomentumBalance& problem, Eigen::VectorXd& u, const SteadyTolerance& tolerance,
                         SolverStats& stats);

// max_c |r_c| / (ρp φ_c g sin β): the measure of convergence both solvers use.
double scaled_residual_norm(const MomentumBalance& problem, const Eigen::VectorXd& u);

}  // namespace granflow::continuum
