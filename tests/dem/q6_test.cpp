#include "granflow/dem/q6.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "lattices.hpp"

namespace granflow::dem {
namespace {

using testing::add_particle;

// The one-frame rule the cut-off replaced, for comparison: the first local minimum after the peak
// of a three-bin moving average of g(r).
double first_local_minimum(const InLayerPairDistribution& d) {
  const auto& g = d.g;
  std::vector<double> smooth(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    double s = g[i];
    int n = 1;
    if (i > 0) s += g[i - 1], ++n;
    if (i + 1 < g.size()) s += g[i + 1], ++n;
    smooth[i] = s / n;
  }
  std::size_t peak = std::size_t(std::max_element(smooth.begin(), smooth.end()) - smooth.begin());
  for (std::size_t i = peak + 1; i + 1 < smooth.size(); ++i)
    if (smooth[i] <= smooth[i - 1] && smooth[i] < smooth[i + 1]) return d.r[i];
  return NAN;
}

// A few layers of one kind stacked 1 d apart in y (not neighbours of each other), as one frame.
template <class Make>
MeasurementFrame stack(int layers, Make&& make) {
  MeasurementFrame f;
  for (int l = 0; l < layers; ++l) {
    MeasurementFrame one = make(1.0 + l);
    f.length = one.length, f.width = one.width;
    for (std::size_t j = 0; j < one.size(); ++j) add_particle(f, one.position[j]);
  }
  return f;
}

// The cut-off on dense layers with thermal noise, six seeds each: a hexagonal layer (σ = 0.08 d)
// and a disordered one (overlaps removed from random discs at area fraction 0.72, σ = 0.03 d),
// layers of 20 d × 18–20 d stacked as one frame (4 hexagonal: 1600 particles; 8 disordered:
// 2640). The cut-off
// lands in [1.3, 1.5] d and stays within a narrow band; the one-frame first local minimum
// scatters far more on the disordered layer.
TEST(Q6, CutoffIsTheCentreOfTheTroughOfTheSmoothedPairDistribution) {
  for (int kind = 0; kind < 2; ++kind) {
    double lo = INFINITY, hi = -INFINITY, old_lo = INFINITY, old_hi = -INFINITY;
    for (unsigned seed = 1; seed <= 6; ++seed) {
      std::mt19937_64 rng(seed);
      MeasurementFrame f =
          kind == 0 ? stack(4, [&](double y) { return testing::noisy_hexagonal_layer(20.0, 20, y, 0.08, rng); })
                    : stack(8, [&](double y) { return testing::disordered_dense_layer(20.0, 18.0, 330, y, 0.03, rng); });
      auto d = in_layer_pair_distribution(f, 0.1);
      double c = first_minimum(d), old = first_local_minimum(d);
      std::printf("%s seed %u: cut-off %.3f, first local minimum %.3f\n", kind ? "disordered" : "hexagonal", seed, c, old);
      EXPECT_GE(c, 1.3);
      EXPECT_LE(c, 1.5);
      lo = std::min(lo, c), hi = std::max(hi, c), old_lo = std::min(old_lo, old), old_hi = std::max(old_hi, old);
    }
    EXPECT_LT(hi - lo, kind == 0 ? 0.03 : 0.08) << kind;
    if (kind == 1) {
      EXPECT_GT(old_hi - old_lo, hi - lo);
    }
  }
}

TEST(Q6, CutoffWindowScalesWithTheDiameter) {
  std::mt19937_64 rng(5);
  MeasurementFrame f = testing::noisy_hexagonal_layer(20.0, 20, 1.0, 0.08, rng);
  double c1 = first_minimum(in_layer_pair_distribution(f, 0.1));
  for (auto& x : f.position) x.x *= 2.0, x.y *= 2.0, x.z *= 2.0;
  f.length *= 2.0, f.width *= 2.0;
  EXPECT_NEAR(first_minimum(in_layer_pair_distribution(f, 0.2, 5.0, 0.04), 2.0), 2.0 * c1, 1e-9);
}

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
