#pragma once
// The steady states of the order closure's stress_ratio form and the flow. The coupled state is a
// fixed point μ_c = G(μ_c) (prediction.cpp), and more order can feed back on less stress ratio
// (ordered wall layers that flow faster than a disordered middle hand it part of their weight,
// which raises its stress ratio), so the fixed point need not be unique. Where
// G is order-preserving, its plain iteration from the lowest stress ratio reaches the most
// ordered fixed point and from the highest the least ordered one (the solve accelerates the
// iteration, which could in principle leave a basin; a check that both starts converge to states
// with their own closure fields is part of each solve), so the two extreme starts,
//   ordered:    μ_c = 0 everywhere (the closure's source is q_o),
//   disordered: μ_c = 10 everywhere (q_d),
// bracket every steady state: where they reach the same one it is the only one, and where not the
// two are the ordered slow and the disordered fast branch, or the reverse.
#include "granflow/continuum/prediction.hpp"

namespace granflow::continuum {

// Two predictions are one steady state when their flow rates agree to kSameFlowRate (relative)
// and their order fields to kSameOrder (largest |Δq6|): ten times the coupled solve's own
// tolerances (1e-4, 1e-3).
inline constexpr double kSameFlowRate = 1e-3, kSameOrder = 1e-2;

struct OrderSteadyStates {
  Prediction from_ordered, from_disordered;
  bool two = false;  // the starts reached different steady states
};

// The scene solved from both extreme starts (its own order_start is overridden). Throws
// granflow::Error(bad_input) unless q6 is the stress_ratio closure.
OrderSteadyStates order_steady_states(const io::Scene& scene, const fitting::Rheology& rheology, const Q6Source& q6);

}  // namespace granflow::continuum
