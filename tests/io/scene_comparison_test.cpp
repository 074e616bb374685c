// Comparisons of two scenes (io/scene_comparison.hpp).
#include "granflow/io/scene_comparison.hpp"

#include <gtest/gtest.h>

namespace granflow::io {
namespace {

// The seed, the schedule, the measurement and the continuum do not change the flow; the channel,
// the particles and the time step do.
TEST(SceneComparison, SameFlowIgnoresTheSeedAndTheSchedule) {
  const Scene base = parse_scene("[channel]\nwall_friction = 0.15\n[run]\nsets = 4\nset_time = 100\n");
  EXPECT_TRUE(same_flow(base, base));
  EXPECT_TRUE(same_flow(base, parse_scene("[channel]\nwall_friction = 0.15\n[run]\nsets = 25\nmax_steady_wait = 3000\nseed = 2\n"
                                          "[measure]\nbin_dy = 0.5\n[continuum]\nny = 16\n")));
  for (const char* changed : {"[channel]\nwall_friction = 0.1\n", "[channel]\nwall_friction = 0.15\nlength = 10\n",
                              "[channel]\nwall_friction = 0.15\n[particles]\ncount = 4500\n",
                              "[channel]\nwall_friction = 0.15\n[run]\ndt = 5e-5\n"})
    EXPECT_FALSE(same_flow(base, parse_scene(changed))) << changed;
}

// A prediction is of a scene when the keys the continuum reads agree; the DEM's own keys do not count.
TEST(SceneComparison, PredictionDifferencesNameTheContinuumKeysOnly) {
  const Scene a = parse_scene("[channel]\nwidth = 10\n");
  EXPECT_TRUE(prediction_differences(a, parse_scene("[channel]\nwidth = 10\nbase_thickness = 2\n[run]\nsets = 9\n")).empty());
  const std::vector<std::string> d = prediction_differences(a, parse_scene("[channel]\nwidth = 12\n"));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0], "channel.width = 12 (not 10)");
}

}  // namespace
}  // namespace granflow::io
