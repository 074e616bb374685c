#include "granflow/dem/q6.hpp"

#include <gtest/gtest.h>

#include "lattices.hpp"

namespace granflow::dem {
namespace {

using testing::add_particle;

TEST(Q6, PerfectHexagonalLayerGivesOneWhereverItSits) {
  for (double x0 : {0.0, 0.37, 0.81}) {
    for (double z0 : {0.0, 0.23}) {
      MeasurementFrame f = testing::hexagonal_layer(10.0, 8, 4.3, x0, z0);
      auto psi = bond_order_psi6(f, {1.4, 0.1});
      for (const auto& p : psi) {
        ASSERT_TRUE(p.has_value());
        EXPECT_NEAR(std::abs(*p), 1.0, 1e-9);
        EXPECT_NEAR(p->real(), 1.0, 1e-9);  // rows along x: phase zero
      }
    }
  }
}

TEST(Q6, SquareLayerGivesZeroAwayFromTheWalls) {
  MeasurementFrame f;
  f.length = 10.0;
  f.width = 12.0;
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 10; ++c) add_particle(f, {c + 0.5, 2.0, r - 4.5});
  auto psi = bond_order_psi6(f, {1.4, 0.1});  // diagonal neighbours at √2 > 1.4 are excluded
  for (std::size_t j = 0; j < f.size(); ++j) {
    if (std::abs(f.position[j].z) > 4.0) continue;  // edge rows lack a neighbour
    ASSERT_TRUE(psi[j].has_value());
    EXPECT_NEAR(std::abs(*psi[j]), 0.0, 1e-12);
  }
}

TEST(Q6, ParticlesAtPlusMinusPointTwoInHeightAreNotNeighbours) {
  MeasurementFrame f;
  f.length = 10.0;
  f.width = 10.0;
  add_particle(f, {1.0, 3.0, 0.0});
  add_particle(f, {2.0, 3.2, 0.0});
  add_particle(f, {1.5, 2.8, 0.5});
  auto psi = bond_order_psi6(f, {1.4, 0.1});
  for (const auto& p : psi) EXPECT_FALSE(p.has_value());
  // Within 0.1 in height they are.
  f.position[1].y = 3.05;
  psi = bond_order_psi6(f, {1.4, 0.1});
  EXPECT_TRUE(psi[0].has_value());
  EXPECT_TRUE(psi[1].has_value());
  EXPECT_FALSE(psi[2].has_value());
}

TEST(Q6, NeighboursAcrossThePeriodicBoundaryCount) {
  MeasurementFrame f;
  f.length = 5.0;
  f.width = 10.0;
  add_particle(f, {0.1, 1.0, 0.0});
  add_particle(f, {4.9, 1.0, 0.0});  // 0.2 away through x = 0
  auto psi = bond_order_psi6(f, {1.4, 0.1});
  ASSERT_TRUE(psi[0].has_value());
  EXPECT_NEAR(psi[0]->real(), 1.0, 1e-12);  // a bond along x
}

TEST(Q6, FirstMinimumOfTheInLayerPairDistributionOfAHexagonalLayer) {
  // A hexagonal layer with thermal noise: neighbours at 1, next at √3; the minimum lies between.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.06);
  MeasurementFrame f = testing::hexagonal_layer(30.0, 30, 5.0, 0.0, 0.0);
  for (auto& x : f.position) x.x += noise(rng), x.z += noise(rng);
  double r_min = first_minimum(in_layer_pair_distribution(f, 0.1));
  EXPECT_GT(r_min, 1.2);
  EXPECT_LT(r_min, 1.6);
}

}  // namespace
}  // namespace granflow::dem
