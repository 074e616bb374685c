#pragma once
// The start-up transient ρp φ ∂u/∂t = r(u) (φ frozen) integrated by CVODE (BDF, Newton, the exact
// Jacobian of momentum_balance); also the pseudo-transient route to the steady state.
#include <Eigen/Core>
#include <vector>

#include "granflow/continuum/momentum_balance.hpp"
#include "granflow/continuum/solver_stats.hpp"

namespace granflow::continuum {

// u(t) at each of the increasing output times, starting from u0 at t = 0 (rest: u0 = 0).
std::vector<Eigen::VectorXd> cvode_transient(const MomentumBalance& problem, const Eigen::VectorXd& u0,
                                             const std::vector<double>& times, double relative_tolerance,
                                             SolverStats& stats);

// Integrates from u until the scaled residual meets the tolerance, or u changes by less than the
// tolerance (relative) over a doubling of the time (or t_max); returns whether it did.
bool cvode_steady_solve(const MomentumBalance& problem, Eigen::VectorXd& u, const SteadyTolerance& tolerance,
                        SolverStats& stats, double t_max = 1e6);

}  // namespace granflow::continuum
