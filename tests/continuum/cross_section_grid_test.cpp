// The finite-volume grid: faces, centres, stretching towards the base and the walls.
#include "granflow/continuum/cross_section_grid.hpp"

#include <gtest/gtest.h>

namespace granflow::continuum {
namespace {

TEST(CrossSectionGrid, UniformCellsCoverTheSection) {
  CrossSectionGrid g = make_grid(8, 4, 2.0, -5.0, 5.0, 0.0);
  EXPECT_EQ(g.cells(), 32);
  EXPECT_DOUBLE_EQ(g.y_faces[0], 0.0);
  EXPECT_DOUBLE_EQ(g.y_faces[8], 2.0);
  EXPECT_DOUBLE_EQ(g.z_faces[0], -5.0);
  EXPECT_DOUBLE_EQ(g.z_faces[4], 5.0);
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(g.dy(j), 0.25, 1e-15);
  EXPECT_NEAR(g.z[0], -3.75, 1e-15);
}

TEST(CrossSectionGrid, StretchingRefinesTowardsBaseAndWallsMonotonically) {
  const double s = 0.6;
  CrossSectionGrid g = make_grid(20, 20, 10.0, -5.0, 5.0, s);
  for (int j = 1; j < 20; ++j) EXPECT_GT(g.dy(j), g.dy(j - 1));  // finest at the base
  EXPECT_NEAR(g.dy(0), 10.0 / 20 * (1 - s), 0.05);           // g'(0) = 1 − s
  EXPECT_LT(g.dz(0), g.dz(9));                                 // finest at the walls
  EXPECT_NEAR(g.dz(0), g.dz(19), 1e-12);                       // symmetric
  EXPECT_NEAR(g.z_faces[10], 0.0, 1e-12);
}

TEST(CrossSectionGrid, HalfWidthGridIsTheRightHalfOfTheFullOne) {
  CrossSectionGrid full = make_grid(4, 12, 3.0, -5.0, 5.0, 0.5);
  CrossSectionGrid half = make_grid(4, 6, 3.0, 0.0, 5.0, 0.5, false, true);
  for (int k = 0; k <= 6; ++k) EXPECT_NEAR(half.z_faces[k], full.z_faces[6 + k], 1e-12);
}

}  // namespace
}  // namespace granflow::continuum
