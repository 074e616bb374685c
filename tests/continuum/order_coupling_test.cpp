// The stress_ratio order closure solved with the flow (continuum/prediction.hpp): the bulk of a
// channel orders where the flow's stress ratio is below μ* and stays disordered above it, and the
// converged order field is the closure's own field of the converged flow's stress ratio.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum_scenes.hpp"
#include "granflow/continuum/cross_section_grid.hpp"
#include "granflow/continuum/order_field.hpp"
#include "granflow/continuum/q6_map.hpp"

namespace granflow::continuum {
namespace {

// Ordered bulk below μ_c = 0.45: between tan 22° = 0.40 and tan 28° = 0.53, the stress ratios of
// frictionless-walled channels at those inclinations.
fitting::OrderClosure closure() {
  fitting::OrderClosure c;
  c.form = fitting::OrderClosureForm::stress_ratio;
  c.q_disordered = 0.05, c.q_wall = 0.95, c.length_0 = 1.0, c.length_per_wall_friction = 0.0;
  c.q_ordered = 0.9, c.stress_ratio_threshold = 0.45, c.stress_ratio_width = 0.01;
  return c;
}

Prediction predicted(double beta_deg) {
  const io::Scene scene = testing::channel_scene(30.0, beta_deg, "frictionless", 0.0, 24, 12);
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
  const io::Scene scene = testing::channel_scene(30.0, 22.0, "frictionless", 0.0, 24, 12);
  const CrossSectionGrid grid = make_grid(scene.continuum.ny, scene.continuum.nz, p.height, -0.5 * scene.channel.width,
                                          0.5 * scene.channel.width, scene.continuum.stretching, true, true);
  ASSERT_EQ(grid.ny(), p.field.maps.at("q6").rows());
  const io::SectionMap& mu = p.field.maps.at("mu");
  Eigen::VectorXd mu_c(grid.cells());
  for (int j = 0; j < grid.ny(); ++j)
    for (int k = 0; k < grid.nz(); ++k) mu_c[grid.index(j, k)] = mu(j, k);
  const io::SectionMap own = order_field(grid, closure(), 0.0, mu_c);
  // the passes stop when the field is within 1e-3 of the closure of its own flow
  EXPECT_LE((own - p.field.maps.at("q6")).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace granflow::continuum
