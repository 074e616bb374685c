#pragma once
// The order-field closure (docs/physics.md "Order-field closure"): the q6 map of a channel from its
// scene alone. Order nucleates at the flat sidewalls — their first layer is hexagonal at every
// μpw, q6 ≈ 0.9–1 in the wall bins of every shipped profile — and is screened into the bulk over a
// length that grows with the wall friction; the bumpy base and the free surface disorder; and the
// bulk orders where the flow's stress ratio is low (docs/findings.md "The β = 22° flow orders
// throughout"):
//
//   q6 − ℓ² ∇²q6 = q_loc(μ_c)  in the layer 0 < y < H, |z| < W/2
//   q6 = q_w                  on the sidewalls z = ±W/2
//   q6 = q_d                  on the base y = 0 and the free surface y = H
//   ℓ  = ℓ0 + ℓ1 μpw          (μpw the particle–wall friction of the scene)
//
// with the local order source, by form:
//   wall_nucleation   q_loc = q_d
//   stress_ratio      q_loc = q_d + (q_o − q_d) S(μ_c),  S = 1 / (1 + exp((μ_c − μ*)/w)),
// μ_c = |τ|/P the flow's stress ratio in the cross-section (the continuum's own in a prediction,
// the DEM's continuum measure in the fit), so that the order field and the flow are solved
// together (continuum/prediction.hpp).
//
// The problem is linear in q6 for a given μ_c: q6 = q_d + (q_w − q_d) u + (q_o − q_d) v, where the
// wall influence u solves u − ℓ²∇²u = 0 (u = 1 on the walls, 0 on the base and the surface) and
// the bulk order v solves v − ℓ²∇²v = S (v = 0 on every side) (continuum/order_field.hpp). The
// parameters are fitted across scenes to the DEM's q6 maps (pipeline/order_closure_fit.hpp).
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace granflow::fitting {

enum class OrderClosureForm { wall_nucleation, stress_ratio };
// The file's name of a form: "wall_nucleation" or "stress_ratio", and back (an Error naming the
// unknown one).
const char* order_closure_form_name(OrderClosureForm form);
OrderClosureForm parse_order_closure_form(const std::string& name);

struct OrderClosure {
  double q_disordered = 0.0;              // q_d: the bulk far from the walls, and the base and surface value
  double q_wall = 0.0;                    // q_w: at the sidewalls
  double length_0 = 0.0;                  // ℓ0: the screening length at μpw = 0 (particle diameters)
  double length_per_wall_friction = 0.0;  // ℓ1 = dℓ/dμpw
  // stress_ratio only:
  double q_ordered = 0.0;                 // q_o: the local order where μ_c ≪ μ*
  double stress_ratio_threshold = 0.0;    // μ*: where S = ½
  double stress_ratio_width = 0.0;        // w > 0: the width of the transition in μ_c
  OrderClosureForm form = OrderClosureForm::wall_nucleation;

  // ℓ = ℓ0 + ℓ1 μpw
  double length(double mu_pw) const { return length_0 + length_per_wall_friction * mu_pw; }
  // The ordered share S(μ_c) of the local source (0 in the wall_nucleation form).
  double ordered_share(double mu_c) const {
    if (form == OrderClosureForm::wall_nucleation) return 0.0;
    return 1.0 / (1.0 + std::exp((mu_c - stress_ratio_threshold) / stress_ratio_width));
  }
  // The form's number of parameters: the first 4 or all 7 of kOrderClosureParameters.
  std::size_t parameter_count() const { return form == OrderClosureForm::wall_nucleation ? 4 : 7; }
};

// The parameters' names in the file and in tables, in the order of the fit's parameter block.
inline constexpr std::size_t kMaxOrderClosureParameters = 7;
inline constexpr std::array<const char*, kMaxOrderClosureParameters> kOrderClosureParameters = {
    "q_disordered", "q_wall", "length_0", "length_per_wall_friction", "q_ordered", "stress_ratio_threshold",
    "stress_ratio_width"};
// The members in that order.
inline constexpr std::array<double OrderClosure::*, kMaxOrderClosureParameters> kOrderClosureMembers = {
    &OrderClosure::q_disordered,           &OrderClosure::q_wall,   &OrderClosure::length_0,
    &OrderClosure::length_per_wall_friction, &OrderClosure::q_ordered, &OrderClosure::stress_ratio_threshold,
    &OrderClosure::stress_ratio_width};

// What the fit says about the parameters (all from the fit, none needed to predict); entries
// beyond the form's parameter_count() are NaN.
struct OrderClosureFitSummary {
  // Standard errors and covariance clustered by scene (pipeline/order_closure_fit.hpp): the bins
  // of one map are not independent, the scenes are.
  std::array<double, kMaxOrderClosureParameters> standard_error{};
  std::array<std::array<double, kMaxOrderClosureParameters>, kMaxOrderClosureParameters> covariance{};
  long n_points = 0;              // bins fitted
  double rms = 0.0;               // RMS of q6_model − q6_DEM over them
  std::vector<std::string> scenes;  // the profiles fitted (file stems)
};

}  // namespace granflow::fitting
