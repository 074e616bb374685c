#pragma once
// The steady nonlocal fluidity and the momentum balance as one Newton system, the alternative to
// the fixed point of nonlocal_fluidity.hpp ([continuum] nonlocal_solver = "newton"). Unknowns per
// cell: the velocity u and the excess fluidity Δ = g − g_loc, interleaved (u_c, Δ_c). Residuals:
//
//   momentum:  r_c(u; Δ)  with the flow rule γ̇ = μ (g_loc(μ) + Δ_f) at the faces (nonlocal_flow_rule.hpp),
//   fluidity:  Σ_f T_f (g_c − g_f) + κ_c A_c Δ_c = 0,   g = g_loc(μ_c(u, Δ)) + Δ,
//
// the second the field solver's −∇²g + κ (g − g_loc) = 0 (screened_poisson.hpp) with the same
// two-point fluxes and boundary conditions, κ = |μ_c − μs|/(A d)² and μ_c the cell-mean stress
// ratio of the flow. KINSOL Newton with a line search; the Jacobian by difference quotients on its
// band: a cell's fluidity residual reaches the velocities of cells two faces away (its neighbours'
// μ), a half-bandwidth of 4 nz + 3 in the interleaved order. Steady form only (the dynamic form's
// rest state g = 0 is a root too, which Newton does not avoid).
#include <Eigen/Core>

#include "granflow/continuum/continuation.hpp"
#include "granflow/continuum/momentum_balance.hpp"
#include "granflow/continuum/nonlocal_fluidity.hpp"

namespace granflow::continuum {

// From the local steady state in (problem, u) to the nonlocal one by Newton; the problem is left
// with the excess set. The result's change is the fixed point's measure, max |g_field − g| / max g,
// of the answer. Throws Error(no_solution) if Newton does not converge, Error(bad_input) for the
// dynamic form.
NonlocalResult solve_nonlocal_newton(MomentumBalance& problem, Eigen::VectorXd& u, const NonlocalModel& model,
                                     const ContinuationOptions& options, SolverStats& stats);

}  // namespace granflow::continuum
