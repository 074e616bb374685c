#pragma once
// The flow rule of the nonlocal fluidity at one face (docs/numerics.md "The nonlocal flow rule"):
//
//   γ̇ = μ g,   g = g_loc(μ, P) + Δ,
//
// with g_loc the local fluidity of the face's law (nonlocal_fluidity.hpp) and Δ the nonlocal excess
// g − g_loc of the fluidity field, held fixed. In inertial-number units (I = γ̇ d/√(P/ρp),
// D = Δ d/√(P/ρp)), since μ g_loc = √(P/ρp)/d · I_loc(μ) with I_loc the inverse of the law's μ(I):
//
//   I = J + D μ(J),   J = I_loc ≥ 0 the law's own inertial number,
//
// solved for J, and μ_Δ(I) = μ(J). Its branches:
//   D = 0:                J = I, μ_Δ = μ(I): the local law itself, evaluated by the same call;
//   D > 0, D μ(0) ≥ I:    below yield, J = 0, μ_Δ = I/D (the creep the excess fluidity carries);
//   otherwise:            J from I = J + D μ(J), dμ_Δ/dI = μ'(J)/(1 + D μ'(J)).
// D < 0 (a fluidity below the local one: g = 0 at the base, the dynamic form's saturation) raises
// the stress needed for a given rate. The face's stress is then τ = μ_Δ(I) P g_n/|γ̇|_ε, exactly as
// the local law's (momentum_balance.hpp), so Δ = 0 is the local discretisation bit for bit and
// the nonlocal one tends to it as A → 0.
#include "granflow/continuum/local_rheology.hpp"

namespace granflow::continuum {

struct NonlocalFriction {
  double mu = 0.0;     // μ_Δ(I)
  double slope = 0.0;  // dμ_Δ/dI
};

// μ_Δ(I) and its slope for a non-zero excess D (in inertial-number units). Throws
// Error(no_solution) if a negative excess leaves I = J + D μ(J) without a root.
NonlocalFriction excess_friction(double I, double D, const LocalRheology& law);

// μ_Δ(I) and its slope; D = 0 is the local law, inline, as every face of a local solve asks.
inline NonlocalFriction nonlocal_friction(double I, double D, const LocalRheology& law) {
  if (D != 0.0) return excess_friction(I, D, law);
  NonlocalFriction f;
  law.mu(I, f.mu, f.slope);
  return f;
}

}  // namespace granflow::continuum
