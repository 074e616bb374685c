// The stress_ratio order closure solved with the flow (continuum/prediction.hpp): the bulk of a
// channel orders where the flow's stress ratio is below μ* and stays disordered above it, and the
// converged order field is the closure's own field of the converged flow's stress ratio.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum_scenes.hpp"
#include "granflow/continuum/cross_section_grid.hpp"
#include "granflow/continuum/order_field.hpp"
#include "granflow/continuum/order_steady_states.hpp"
#include "granflow/continuum/q6_map.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum {
namespace {

// Ordered bulk below μ_c = 0.45: between tan 22° = 0.40 and tan 28° = 0.53, the stress ratios of
// frictionless-walled channels at those inclinations.
fitting::OrderClosure closure() {
  // q_d, q_w, ℓ0, ℓ1, q_o, μ*, w
  return {0.05, 0.95, 1.0, 0.0, 0.9, 0.45, 0.01, fitting::OrderClosureForm::stress_ratio};
}

io::Scene frictionless_channel(double beta_deg) {
  return testing::channel_scene(30.0, beta_deg, "frictionless", 0.0, 24, 12);
}

Prediction predicted(double beta_deg, io::OrderStart start = io::OrderStart::flow) {
  io::Scene scene = frictionless_channel(beta_deg);
  scene.continuum.order_start = start;
  return predict(scene, testing::table_one(), q6_from_closure(closure(), 0.0, "test"));
}

// q6 at mid-height on the centre line.
double centre_q6(const Prediction& p) {
  const io::SectionMap& q6 = p.field.maps.at("q6");
  return q6(q6.rows() / 2, q6.cols() / 2);
}

TEST(OrderCoupling, TheBulkOrdersBelowTheThresholdStressRatio) {
  const Prediction gentle = predicted(22.0), steep = predicted(28.0);
  EXPECT_GT(centre_q6(gentle), 0.85) << "tan 22° < μ*: ordered";
  EXPECT_LT(centre_q6(steep), 0.1) << "tan 28° > μ*: disordered";
  EXPECT_GE(gentle.order_passes, 2);  // convergence is seen between two passes
  EXPECT_LE(gentle.order_passes, 30);
  EXPECT_EQ(gentle.field.attributes.at("order_passes"), double(gentle.order_passes));
}

TEST(OrderCoupling, TheOrderFieldIsTheClosureOfTheFlowsOwnStressRatio) {
  const Prediction p = predicted(22.0);
  const io::Scene scene = frictionless_channel(22.0);
  const CrossSectionGrid grid =
      make_grid(static_cast<int>(scene.continuum.ny), static_cast<int>(scene.continuum.nz), p.height,
                -0.5 * scene.channel.width, 0.5 * scene.channel.width, scene.continuum.stretching, true, true);
  ASSERT_EQ(grid.ny(), p.field.maps.at("q6").rows());
  const io::SectionMap& mu = p.field.maps.at("mu");
  Eigen::VectorXd mu_c(grid.cells());
  for (int j = 0; j < grid.ny(); ++j)
    for (int k = 0; k < grid.nz(); ++k) mu_c[grid.index(j, k)] = mu(j, k);
  const io::SectionMap own = order_field(grid, closure(), 0.0, mu_c);
  // the passes stop when the field is within 1e-3 of the closure of its own flow
  EXPECT_LE((own - p.field.maps.at("q6")).cwiseAbs().maxCoeff(), 1e-3);
}

// Without wall shear the stress ratio is tan β wherever the layer has weight, whatever the order,
// so the coupled state is unique: every start reaches it. The flow start is that stress ratio
// (measured: 3 passes, the cells at the free surface moving a little); the disordered start at
// 22°, whose steady bulk is ordered, needs more (measured: 5), which shows the start was taken.
TEST(OrderCoupling, EveryStartReachesTheOneSteadyStateOfAChannelWithoutWallShear) {
  const Prediction from_flow = predicted(22.0);
  const Prediction from_disordered = predicted(22.0, io::OrderStart::disordered);
  EXPECT_GT(from_disordered.order_passes, from_flow.order_passes);
  const OrderSteadyStates states =
      order_steady_states(frictionless_channel(22.0), testing::table_one(), q6_from_closure(closure(), 0.0, "test"));
  EXPECT_FALSE(states.two);
  for (const Prediction* p : {&states.from_ordered, &states.from_disordered}) {
    EXPECT_NEAR(p->flow_rate, from_flow.flow_rate, 1e-4 * from_flow.flow_rate);
    EXPECT_GT(centre_q6(*p), 0.85);
  }
}

// A bistable channel: an ordered law much weaker than the disordered one (μs 0.20 against 0.33,
// as the continuum fit to the shipped data gives) and a sharp threshold μ* = 0.492 a little above
// tan 25° = 0.466. Ordered throughout, the flow is nearly uniform across the width and its stress
// ratio stays near tan β, below μ*: it stays ordered. Disordered in the middle, the ordered layers
// the walls nucleate flow faster and hand part of their weight to the middle through the shear
// between the columns, whose stress ratio rises above μ*: it stays disordered (in the shipped
// β = 25° scene the middle's stress ratio is 0.478 and 0.515 on the two branches). At 24.5° and
// 25.5° there is one steady state.
fitting::Rheology weak_ordered_law() {
  fitting::Rheology r;
  r.disordered = {0.083, 0.330, 0.746, 0.440, 0.570, 0.245, 1.798};
  r.ordered = {0.961, 0.203, 0.642, 0.440, 0.626, 0.305, 1.798};
  return r;
}

fitting::OrderClosure sharp_threshold() {
  return {0.0, 1.0, 1.05, 0.0, 0.59, 0.492, 0.004, fitting::OrderClosureForm::stress_ratio};
}

TEST(OrderCoupling, BothStartsFindTheTwoSteadyStatesOfABistableChannel) {
  const Q6Source q6 = q6_from_closure(sharp_threshold(), 0.0, "test");
  const OrderSteadyStates bistable = order_steady_states(frictionless_channel(25.05), weak_ordered_law(), q6);
  EXPECT_TRUE(bistable.two);
  EXPECT_GT(centre_q6(bistable.from_ordered), 0.5);
  EXPECT_LT(centre_q6(bistable.from_disordered), 0.3);
  EXPECT_GT(bistable.from_ordered.flow_rate, 1.1 * bistable.from_disordered.flow_rate) << "the ordered branch is faster";
  for (double beta : {24.5, 25.5})
    EXPECT_FALSE(order_steady_states(frictionless_channel(beta), weak_ordered_law(), q6).two) << beta;
}

// Started from a steady state's own stress ratio (as the prediction band starts its moved
// solves), the coupled solve is there at once — its second pass confirms it — and stays on that
// steady state's branch where there are two.
TEST(OrderCoupling, AStartFromASteadyStatesStressRatioStaysOnItsBranch) {
  const Q6Source q6 = q6_from_closure(sharp_threshold(), 0.0, "test");
  const io::Scene scene = frictionless_channel(25.05);
  const OrderSteadyStates states = order_steady_states(scene, weak_ordered_law(), q6);
  ASSERT_TRUE(states.two);
  const double tan_beta = std::tan(io::inclination_rad(scene.channel));
  for (const Prediction* branch : {&states.from_ordered, &states.from_disordered}) {
    PredictionOptions options;
    options.initial_stress_ratio = stress_ratio_of(branch->field, tan_beta);
    const Prediction again = predict(scene, weak_ordered_law(), q6, options);
    EXPECT_EQ(again.order_passes, 2);
    EXPECT_NEAR(again.flow_rate, branch->flow_rate, 1e-4 * branch->flow_rate);
  }
}

TEST(OrderCoupling, SteadyStatesNeedTheStressRatioClosure) {
  try {
    order_steady_states(frictionless_channel(22.0), testing::table_one(), uniform_q6(0.5));
    FAIL() << "a uniform q6 has no coupled steady states";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_input);
    EXPECT_NE(std::string(e.what()).find("stress_ratio order closure"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace granflow::continuum
