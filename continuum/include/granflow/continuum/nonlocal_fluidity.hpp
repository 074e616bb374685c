#pragma once
// The nonlocal granular fluidity (Kamrin & Koval 2012; Henann & Kamrin 2013), steady form, on the
// cross-section (docs/physics.md "Nonlocal fluidity"):
//
//   ξ² ∇²g = g − g_loc(μ, P),   ξ = A d / √|μ − μs|,   the flow rule γ̇ = μ g,
//   g_loc = √(P/(ρp d²)) I(μ)/μ  for μs < μ < μm,   I(μ) = I0 (μ − μs)/(μm − μ)  (the inverse of μ(I)),
//   g_loc = 0                    for μ ≤ μs,
//
// with the q6-weighted μs, μm, I0 of each cell, μ = |τ|/P of the flow. Written as the field
// solver's problem, −∇²g + κ (g − g_loc) = 0 with κ = 1/ξ² = |μ − μs|/(A d)², which stays finite at
// μ = μs where ξ diverges. Boundary conditions ∂g/∂n = 0 on the free surface, the sidewalls and a
// symmetry plane, and at the base by default too ([continuum] fluidity_base = "zero_flux"), as in
// Henann & Kamrin's implementation: no wall or base imposes a fluidity, the creep below the yield
// stress is the fluidity spread from the flowing layer over ξ; "no_fluidity" sets g = 0 at the
// base instead. As A → 0, g → g_loc and the flow rule returns the local μ(I).
//
// [continuum] nonlocal_form = "dynamic" takes instead the steady states of the dynamic form
// (Henann & Kamrin 2014; Kamrin & Henann 2015), t0 ∂g/∂t = A²d² ∇²g + (μ − μs) g − c g²:
//
//   A²d² ∇²g + (μ − μs) g − c g² = 0,   c = μ (μm − μ) √(ρp d²/P) / I0,
//
// c being the coefficient that makes g_loc the flowing root of the homogeneous problem
// ((μ − μs) = c g_loc for μs < μ < μm). It keeps the rest state g = 0 everywhere: a layer whose
// slowest fluidity mode k₁ has A²d²k₁² > μ − μs (rest stable) does not flow — the stopping height.
// With g = 0 at the base and ∂g/∂n = 0 at the surface of a layer at tan β, k₁ = π/(2H):
//   h_stop = (π/2) A d / √(tan β − μs).
// Solved with the same field solver (κ ≥ 0) by the iteration
//   −A²d² ∇²g_new + (c g_old + (μs − μ)⁺) g_new = (μ − μs)⁺ g_old,
// whose fixed points are the steady states, and which contracts to g = 0 below the stopping height
// (reported as stopped: the flow is then at rest).
//
// Coupling with the momentum balance: a fixed point. From the current flow, μ and P per cell give
// g (one screened Poisson solve); the momentum balance with the flow rule γ̇ = μ (g_loc(μ) + Δ) at
// the faces, Δ = g − g_loc the excess of the cells (nonlocal_flow_rule.hpp), gives the next flow
// (Newton); until the field's g is the fluidity the flow was solved with, to the tolerance. The
// local steady state is where it starts, solved with Δ = 0: at A = 0 (ξ = 0, g = g_loc) it is the
// fixed point and comes back bit for bit, and as A → 0 the flow tends to it. φ and P stay those of
// the local steady state: near the free surface P → 0 while the spread fluidity stays finite, so
// I = γ̇ d/√(P/ρp) has no bound there and φ(I) would not be the dense law's; the height is the
// local one's too.
#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <optional>
#include <vector>

#include "granflow/continuum/continuation.hpp"
#include "granflow/fitting/rheology.hpp"
#include "granflow/continuum/kinsol_steady_solver.hpp"
#include "granflow/continuum/local_rheology.hpp"
#include "granflow/continuum/momentum_balance.hpp"
#include "granflow/continuum/screened_poisson.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::continuum {

// g_loc per cell for the cells' μ and P (μ clamped just below μm, where I(μ) diverges).
Eigen::VectorXd local_fluidity(const Eigen::VectorXd& mu, const Eigen::VectorXd& P, const std::vector<LocalRheology>& laws,
                               double d, double rho_p);


// The dynamic form's g² coefficient c per cell (0 where P ≤ 0).
Eigen::VectorXd fluidity_saturation(const Eigen::VectorXd& mu, const Eigen::VectorXd& P,
                                    const std::vector<LocalRheology>& laws, double d, double rho_p);

// What the nonlocal rheology of a scene is: A, the form and the base condition. With an ordered
// amplitude A_o, a cell of order q6 takes A(q6) = A_d + w (A_o − A_d), w the rheology's order
// weight (q6 − q̄6,dis)/(q̄6,ord − q̄6,dis) clamped to [0, 1] (fitting/nonlocal_amplitude.hpp).
struct NonlocalModel {
  double amplitude = 0.48;                  // A, or A_d with an ordered amplitude
  std::optional<double> ordered_amplitude;  // A_o
  const fitting::Rheology* rheology = nullptr;  // whose order weight interpolates A (with A_o)
  io::NonlocalForm form = io::NonlocalForm::steady;
  io::FluidityBase base = io::FluidityBase::zero_flux;

  double amplitude_at(double q6) const {
    if (!ordered_amplitude) return amplitude;
    const double w = std::clamp(rheology->order_weight(q6), 0.0, 1.0);
    return (1.0 - w) * amplitude + w * *ordered_amplitude;  // A_d at w = 0 and A_o at w = 1 exactly
  }
  // ξ = 0 everywhere: g = g_loc
  bool is_local() const { return amplitude == 0.0 && ordered_amplitude.value_or(0.0) == 0.0; }
};

// (A d)² per cell, A at the cell law's q6.
Eigen::VectorXd squared_cooperative_scale(const std::vector<LocalRheology>& laws, const NonlocalModel& model, double d);

// κ = |μ − μs|/(A d)² per cell.
Eigen::VectorXd cooperativity(const Eigen::VectorXd& mu, const std::vector<LocalRheology>& laws,
                              const Eigen::VectorXd& Ad2);

// The fluidity's boundary conditions: ∂g/∂n = 0 on every side, or g = 0 at the base.
FieldBoundaries fluidity_boundaries(const NonlocalModel& model);

// One pass of the field from μ and P of the current flow: the steady form's g, or the dynamic
// form's next iterate from g_old (the fluidity the flow was solved with; unused by the steady form).
Eigen::VectorXd fluidity_field(const MomentumBalance& problem, const Eigen::VectorXd& mu, const NonlocalModel& model,
                               const Eigen::VectorXd& g_old);

struct NonlocalResult {
  Eigen::VectorXd fluidity;  // g per cell of the problem's grid
  Eigen::VectorXd excess;    // Δ per cell, the excess the flow was solved with (set in the problem)
  int iterations = 0;
  double change = 0.0;       // max |g − g_flow| / max g of the last iteration
  bool stopped = false;      // the dynamic form fell to its rest state g = 0: no flow
};

// From the local steady state in (problem, u) to the nonlocal one; the problem is left with the
// fluidity set. Throws Error(no_solution) if the fixed point does not settle.
NonlocalResult relax_to_nonlocal(MomentumBalance& problem, Eigen::VectorXd& u, const NonlocalModel& model,
                                 const ContinuationOptions& options, SolverStats& stats);

}  // namespace granflow::continuum
