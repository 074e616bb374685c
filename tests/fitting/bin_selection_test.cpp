// The bin selection rules of bin_selection.hpp, counted exactly, with their edges.
#include "granflow/fitting/bin_selection.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "granflow/io/error.hpp"

namespace granflow::fitting {
namespace {

FitBin bin(double I, double q6, double height = kNotMeasured, double depth = kNotMeasured) {
  FitBin b;
  b.I = I, b.mu = 0.4, b.phi = 0.6, b.q6 = q6, b.height = height, b.depth = depth;
  b.mu_std = 0.01, b.phi_std = 0.01;
  return b;
}

std::vector<std::size_t> counts(const BinSelection& s) {
  std::vector<std::size_t> c;
  for (const RuleCount& r : s.dropped) c.push_back(r.count);
  return c;
}

TEST(BinSelection, EachRuleDropsExactlyItsBinsInOrder) {
  FitData bins;
  // 1. undefined: NaN mean, NaN std (a NaN-std bin is also below the I floor: counted once, here)
  bins.push_back(bin(std::nan(""), 0.1, 5, 5));
  FitBin nan_std = bin(1e-5, 0.1, 5, 5);
  nan_std.phi_std = std::nan("");
  bins.push_back(nan_std);
  // 2. not flowing: below the floor, negative, and one also near the base (counted here, not at 3)
  bins.push_back(bin(5e-4, 0.1, 5, 5));
  bins.push_back(bin(-0.01, 0.1, 5, 5));
  bins.push_back(bin(1e-4, 0.1, 0.5, 5));
  // 3. near the base (height < 1), one also near the surface
  bins.push_back(bin(0.1, 0.1, 0.5, 5));
  bins.push_back(bin(0.1, 0.95, 0.99, 0.2));
  // 4. near the surface (depth < 1; negative depth is above the surface)
  bins.push_back(bin(0.1, 0.1, 5, 0.5));
  bins.push_back(bin(0.1, 0.1, 5, -0.3));
  // flowing: edges are kept (I = floor, height = depth = exclusion), and positionless bins
  bins.push_back(bin(1e-3, 0.05, 1.0, 1.0));  // disordered
  bins.push_back(bin(0.2, 0.1));               // disordered, CSV-like
  bins.push_back(bin(0.3, 0.2, 3, 3));         // q6 = 0.2 is not < 0.2: partially ordered
  bins.push_back(bin(0.3, 0.5, 3, 3));         // partially ordered
  bins.push_back(bin(0.3, 0.93, 3, 3));        // q6 = 0.93 is not > 0.93: partially ordered
  bins.push_back(bin(0.3, 0.931, 3, 3));       // ordered
  bins.push_back(bin(0.4, 1.0));               // ordered
  BinSelection s = select_bins(bins, SelectionRules{});
  EXPECT_EQ(s.total, 16u);
  EXPECT_THAT(counts(s), ::testing::ElementsAre(2, 3, 2, 2, 0, 3));
  EXPECT_EQ(s.flowing.size(), 7u);
  ASSERT_EQ(s.disordered.size(), 2u);
  EXPECT_EQ(s.disordered[0].I, 1e-3);
  ASSERT_EQ(s.ordered.size(), 2u);
  EXPECT_EQ(s.ordered[0].q6, 0.931);
  EXPECT_EQ(s.dropped[1].rule, "not flowing: I < 0.001");
  EXPECT_EQ(s.dropped[2].rule, "near the base: centre less than 1 above y = 0");
  EXPECT_EQ(s.dropped[3].rule, "near the free surface: centre less than 1 below it");
  EXPECT_EQ(s.dropped[4].rule, "near a sidewall: centre less than 0 from it");
  EXPECT_EQ(s.dropped[5].rule, "partially ordered: 0.2 <= q6 <= 0.93 (model check only)");
  // Every bin is accounted for once.
  std::size_t sum = s.disordered.size() + s.ordered.size();
  for (std::size_t c : counts(s)) sum += c;
  EXPECT_EQ(sum, s.total);
}

// Rule 5, off by default: with wall_exclusion = 1 the bins whose centre lies within 1 of a sidewall
// go, the edge (distance = exclusion) is kept, and bins without a position pass.
TEST(BinSelection, WallExclusionDropsTheWallLayers) {
  FitBin wall = bin(0.3, 0.95, 3, 3), edge = wall, inside = wall;
  wall.wall_distance = 0.5, edge.wall_distance = 1.0, inside.wall_distance = 2.5;
  const FitData bins = {wall, edge, inside, bin(0.3, 0.95)};
  EXPECT_EQ(select_bins(bins, SelectionRules{}).ordered.size(), 4u) << "no wall rule by default";
  SelectionRules rules;
  rules.wall_exclusion = 1.0;
  const BinSelection s = select_bins(bins, rules);
  EXPECT_THAT(counts(s), ::testing::ElementsAre(0, 0, 0, 0, 1, 0));
  EXPECT_EQ(s.ordered.size(), 3u);
  EXPECT_EQ(s.dropped[4].rule, "near a sidewall: centre less than 1 from it");
  rules.wall_exclusion = -1.0;
  EXPECT_THROW(select_bins(bins, rules), Error);
}

TEST(BinSelection, ThresholdsAreFlags) {
  FitData bins = {bin(0.1, 0.3, 3, 3), bin(0.1, 0.85, 3, 3), bin(0.01, 0.1, 1.5, 3), bin(0.1, 0.1, 3, 1.5)};
  SelectionRules rules;
  rules.disordered_q6_max = 0.35;
  rules.ordered_q6_min = 0.8;
  rules.I_floor = 0.05;
  rules.base_exclusion = 2.0;
  rules.surface_exclusion = 2.0;
  BinSelection s = select_bins(bins, rules);
  EXPECT_THAT(counts(s), ::testing::ElementsAre(0, 1, 0, 1, 0, 0));
  EXPECT_EQ(s.disordered.size(), 1u);
  EXPECT_EQ(s.ordered.size(), 1u);
  rules.base_exclusion = 0.0, rules.surface_exclusion = 0.0, rules.I_floor = 0.0;
  EXPECT_THAT(counts(select_bins(bins, rules)), ::testing::ElementsAre(0, 0, 0, 0, 0, 0));
}

TEST(BinSelection, CsvBinsWithoutStdAreDefined) {
  FitBin b = bin(0.1, 0.1);
  b.mu_std.reset(), b.phi_std.reset();
  EXPECT_EQ(select_bins({b}, {}).disordered.size(), 1u);
}

TEST(BinSelection, InconsistentRulesAreErrors) {
  SelectionRules rules;
  rules.disordered_q6_max = 0.95;
  EXPECT_THROW(select_bins({}, rules), Error);
  rules = {};
  rules.I_floor = -1;
  EXPECT_THROW(validate(rules), Error);
  rules = {};
  rules.ordered_q6_min = 1.5;
  EXPECT_THROW(validate(rules), Error);
}

}  // namespace
}  // namespace granflow::fitting
