#pragma once
// The order-field closure (fitting/order_closure.hpp) fitted with Ceres to the q6 maps of DEM
// profiles of several scenes at once.
//
// Each profile's map is predicted on its own bin grid — the bins as cells, the walls at ±W/2, the
// base at y = 0, the free surface at H (the mean over the columns of fitting::free_surface_height)
// — and compared at every bin below H with a measured q6:
//   r_b = q6_b(θ) − q6_DEM,b,   q6 = q_d + (q_w − q_d) u(s) + (q_o − q_d) v(s, μ*, w),   χ² = Σ r_b²
// with s = ℓ² = (ℓ0 + ℓ1 μpw)², v = 0 in the wall_nucleation form, and in the stress_ratio form
// the DEM's own stress ratio μ_c (fitting::continuum_measure; tan β in a bin without one) in S.
// Unweighted, since the measure of the closure is its q6 RMS, not a likelihood. The Jacobian is
// analytic (continuum/order_field.hpp gives every ∂q6/∂θ).
// Bounds: q_d, q_w, q_o ∈ [0, 1], ℓ0 ≥ 0.05 d, ℓ1 ≥ 0 (ℓ > 0 at every μpw ≥ 0), μ* ∈ [0.05, 2],
// w ∈ [0.002, 0.5].
//
// Standard errors: the residuals of one map are correlated over the screening length and its
// misfit is mostly the scene's own (the side an ordered band nucleated on, how far a transient
// got), so bins are not independent draws — scenes are. The covariance is the sandwich estimator
// clustered by scene, over the parameters not at a bound (NaN for those at one, and for all when
// there are no more scenes than free parameters, since Σ g gᵀ then has rank below theirs):
//   V = B⁻¹ (Σ_s g_s g_sᵀ) B⁻¹ · S/(S − 1),   B = Σ_s J_sᵀ J_s,   g_s = J_sᵀ r_s.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "granflow/fitting/order_closure.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::pipeline {

struct OrderClosureFit {
  fitting::OrderClosure closure;
  fitting::OrderClosureFitSummary summary;
  std::vector<double> scene_rms;  // per profile, in the order given
};

// At least two profiles at two different μpw (ℓ1 needs both); sources name them (their stems
// become summary.scenes). Throws naming the profile without a q6 map (or, for the stress_ratio
// form, without the stress fields of its μ_c).
OrderClosureFit fit_order_closure(const std::vector<const io::Profiles*>& profiles,
                                  const std::vector<std::string>& sources, fitting::OrderClosureForm form);

// One profile's residuals r_b (bins below the surface with a measured q6, row by row) and their
// Jacobian ∂r_b/∂θ over the closure form's parameters (kOrderClosureParameters order) at the
// given closure: what the fit minimises, for its tests.
struct OrderMapResiduals {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
};
OrderMapResiduals order_map_residuals(const io::Profiles& profiles, const std::string& source,
                                      const fitting::OrderClosure& closure);

}  // namespace granflow::pipeline
