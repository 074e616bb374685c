#include "granflow/continuum/order_steady_states.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/io/error.hpp"

namespace granflow::continuum {

namespace {

bool same_steady_state(const Prediction& a, const Prediction& b) {
  const io::SectionMap &qa = a.field.maps.at("q6"), &qb = b.field.maps.at("q6");
  if (qa.rows() != qb.rows() || qa.cols() != qb.cols()) return false;
  const double scale = std::max({std::abs(a.flow_rate), std::abs(b.flow_rate), 1e-300});
  return std::abs(a.flow_rate - b.flow_rate) <= kSameFlowRate * scale && (qa - qb).cwiseAbs().maxCoeff() <= kSameOrder;
}

Prediction predicted_from(io::Scene scene, io::OrderStart start, const fitting::Rheology& rheology,
                          const Q6Source& q6) {
  scene.continuum.order_start = start;
  return predict(scene, rheology, q6);
}

}  // namespace

OrderSteadyStates order_steady_states(const io::Scene& scene, const fitting::Rheology& rheology, const Q6Source& q6) {
  if (!orders_on_the_flow(q6))
    throw Error(scene.source + ": the steady states of order and flow need the stress_ratio order closure (q6 is " +
                    q6.source + ")",
                ErrorKind::bad_input);
  OrderSteadyStates states{predicted_from(scene, io::OrderStart::ordered, rheology, q6),
                           predicted_from(scene, io::OrderStart::disordered, rheology, q6), false};
  states.two = !same_steady_state(states.from_ordered, states.from_disordered);
  return states;
}

}  // namespace granflow::continuum
