#pragma once
// The order field of the closure (fitting/order_closure.hpp) on a cross-section grid whose z ends
// are the two sidewalls (docs/numerics.md "The order field").
//
// With κ = 1/ℓ², both parts of q6 = q_d + (q_w − q_d) u + (q_o − q_d) v solve the screened
// Poisson problem (screened_poisson.hpp) with Dirichlet values on all four sides, so one
// factorisation serves them and every derivative:
//   wall influence  −∇²u + κ u = 0,        u = 1 on the walls, 0 on the base and the surface;
//   bulk order      −∇²v + κ (v − S) = 0,  v = 0 on every side, S = S(μ_c) the ordered share.
// Derivatives, for the fit (s = ℓ², dκ/ds = −κ², each one back-substitution without the
// boundary terms):
//   (K + κM) ∂u/∂s = κ² M u,   (K + κM) ∂v/∂s = κ² M (v − S),   (K + κM) ∂v/∂θ = κ M ∂S/∂θ
// with ∂S/∂μ* = S(1 − S)/w and ∂S/∂w = S(1 − S)(μ_c − μ*)/w². Second order in the grid spacing on a
// smooth grid (tested against the 1D limit u = cosh(z/ℓ)/cosh(W/2ℓ) far from base and surface).
#include <Eigen/Core>
#include <array>

#include "granflow/continuum/cross_section_grid.hpp"
#include "granflow/fitting/order_closure.hpp"
#include "granflow/io/hdf5_file.hpp"

namespace granflow::continuum {

// q6 at the cells and its derivatives in the form's parameters (kOrderClosureParameters order;
// those beyond closure.parameter_count() are left empty).
struct OrderFieldSolution {
  Eigen::VectorXd q6;
  std::array<Eigen::VectorXd, fitting::kMaxOrderClosureParameters> derivative;
};

// stress_ratio: μ_c at the cells (c = j·nz + k; unused by the wall_nucleation form, which may
// pass an empty vector). Throws unless ℓ > 0 and finite at μpw and every μ_c the form uses is
// finite.
OrderFieldSolution order_field_with_derivatives(const CrossSectionGrid& grid, const fitting::OrderClosure& closure,
                                                double mu_pw, const Eigen::VectorXd& stress_ratio);

// q6 = q_d + (q_w − q_d) u + (q_o − q_d) v at the cells, [ny][nz], with ℓ = ℓ0 + ℓ1 μpw.
io::SectionMap order_field(const CrossSectionGrid& grid, const fitting::OrderClosure& closure, double mu_pw,
                           const Eigen::VectorXd& stress_ratio);

}  // namespace granflow::continuum
