// The largest grid of the edge cases, 400 × 100 with stretching (label "slow": ~15 s).
#include <gtest/gtest.h>

#include <cmath>

#include "continuum_scenes.hpp"

namespace granflow::continuum {
namespace {

TEST(LargeGrid, FourHundredByOneHundredIsFiniteAndNearTheCoarseAnswer) {
  fitting::Rheology r = testing::table_one();
  io::Scene scene = testing::channel_scene(40.0, 28.0, "coulomb", 0.1, 400, 100, 1e-6);
  scene.continuum.stretching = 0.5;
  Prediction fine = predict(scene, r, uniform_q6(r.disordered.q6));
  ASSERT_EQ(fine.outcome, Outcome::flowing);
  for (const auto& [name, map] : fine.field.maps) EXPECT_TRUE(map.allFinite()) << name;
  Prediction coarse = predict(testing::channel_scene(40.0, 28.0, "coulomb", 0.1, 80, 20, 1e-6), r,
                              uniform_q6(r.disordered.q6));
  // the flow rate is grid converged to within a few per cent at 80 × 20 (bench/continuum_bench)
  EXPECT_NEAR(fine.flow_rate, coarse.flow_rate, 0.05 * fine.flow_rate);
  std::printf("400 x 100: Q = %.3f (80 x 20: %.3f), bed %.2f, %ld Newton, %.1f s\n", fine.flow_rate, coarse.flow_rate,
              fine.fixed_bed_height, fine.stats.newton_iterations, fine.run_time_seconds);
}

}  // namespace
}  // namespace granflow::continuum
