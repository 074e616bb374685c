#pragma once
// Which friction coefficient and inertial number a fit is made on.
//
// invariant (the paper's definition, docs/physics.md): μ = |τ|/P with |τ| = √(½ τ:τ) of the whole
//   deviatoric stress and P = −tr σ/3, I = γ̇ d/√(P/ρp) with γ̇ = ∂vx/∂y — the profiles' own
//   `mu` and `inertial_number`.
// continuum: the quantities the continuum model relates. Its closure is the anti-plane shear
//   stress (σxy, σxz) = μ(I) P_h ∇u/|∇u| with the hydrostatic P_h = ρp g cos β ∫_y^H φ dy′, so
//     μ_c = √(σxy² + σxz²) / P_h,   I_c = |∇vx| d / √(P_h/ρp),   |∇vx| = √((∂y vx)² + (∂z vx)²),
//   with P_h from the profile's own φ (midpoint rule over the bins above, half of the bin itself)
//   and ∂z vx by central differences across the columns (one-sided in the wall columns).
//   A DEM flow has normal-stress differences (σzz ≈ 0.8 σyy at the paper's base case) and
//   P ≈ 0.95 (−σyy), so |τ|/P exceeds the σxy/P_h the momentum balance fixes at tan β by ~10 %; a
//   μ(I) fitted on the invariant and used in the continuum closure holds the flow back.
//   The std of μ_c over the sets follows from those of σxy and σxz (P_h's is neglected: it is an
//   integral of φ, whose relative std is a few 1e-3).
#include <string>

#include "granflow/io/profiles_file.hpp"

namespace granflow::fitting {

enum class FrictionMeasure { invariant, continuum };

FrictionMeasure parse_friction_measure(const std::string& name);  // "invariant" | "continuum"
std::string friction_measure_name(FrictionMeasure measure);

struct ContinuumMeasure {
  io::SectionMap I, mu, mu_std;
};

// P_h = ρp g cos β (½ φ_i + Σ_{j>i} φ_j) Δy on every bin of the profile (NaN φ counts as empty);
// needs phi.
io::SectionMap hydrostatic_pressure(const io::Profiles& profiles);

// The continuum's μ_c, I_c and the std of μ_c on the profile's bins (NaN where a field is NaN or
// P_h = 0). Needs phi, vx, shear_rate, stress_xy and stress_xz; an Error names the missing one.
ContinuumMeasure continuum_measure(const io::Profiles& profiles, const std::string& source);

}  // namespace granflow::fitting
