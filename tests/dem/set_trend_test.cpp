// The set-to-set trend test of dem/set_trend.hpp: its false-alarm rate on independent sets and
// its power on a drifting flow.
#include "granflow/dem/set_trend.hpp"

#include <gtest/gtest.h>

#include <random>

namespace granflow::dem {
namespace {

TEST(SetTrend, StudentQuantilesMatchTheTables) {
  // t_{0.975}: 12.706 (1), 2.228 (10), 2.086 (20), 2.042 (30), 1.984 (100) from the standard table.
  EXPECT_DOUBLE_EQ(student_t_975(1), 12.706);
  EXPECT_DOUBLE_EQ(student_t_975(10), 2.228);
  EXPECT_NEAR(student_t_975(20), 2.086, 0.002);
  EXPECT_NEAR(student_t_975(30), 2.042, 0.002);
  EXPECT_NEAR(student_t_975(100), 1.984, 0.002);
}

TEST(SetTrend, AStraightLineIsItsOwnChange) {
  SetTrend t = set_trend(Eigen::Vector4d(10.0, 11.0, 12.0 + 1e-3, 13.0));
  EXPECT_TRUE(t.tested);
  EXPECT_TRUE(t.significant);
  EXPECT_NEAR(t.relative_change, 3.0 / 11.5, 1e-3);
}

TEST(SetTrend, TwoSetsAreNotTested) {
  SetTrend t = set_trend(Eigen::Vector2d(10.0, 12.0));
  EXPECT_FALSE(t.tested);
  EXPECT_FALSE(t.significant);
  EXPECT_NEAR(t.relative_change, 2.0 / 11.0, 1e-12);
}

// Independent Gaussian sets: the test fires in 5 % of runs. 4000 runs give a binomial standard
// deviation of 0.34 %, so 5 ± 1.2 % is ±3.5σ; 4 sets (the shipped runs) use the exact quantile, 20
// the approximation.
class FalseAlarm : public ::testing::TestWithParam<int> {};

TEST_P(FalseAlarm, RateIsFivePerCent) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int runs = 4000;
  int alarms = 0;
  for (int r = 0; r < runs; ++r) {
    Eigen::VectorXd v(GetParam());
    for (auto& x : v) x = 20.0 + noise(rng);
    alarms += set_trend(v).significant;
  }
  EXPECT_NEAR(double(alarms) / runs, 0.05, 0.012);
}

INSTANTIATE_TEST_SUITE_P(Sets, FalseAlarm, ::testing::Values(4, 20));

TEST(SetTrend, ADriftLargeAgainstTheScatterIsCaught) {
  // A 4-set transient changing by 15 scatter widths over the sets: the slope is 11 standard errors,
  // and with the residual variance on 2 degrees of freedom (s²/σ² ~ Exp(1)) the chance that
  // t > 4.3 is 1 − exp(−(11.2/4.3)²) ≈ 0.999.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  int caught = 0;
  for (int r = 0; r < 1000; ++r) {
    Eigen::Vector4d v;
    for (int k = 0; k < 4; ++k) v[k] = 20.0 + 15.0 * k / 3.0 + noise(rng);
    caught += set_trend(v).significant;
  }
  EXPECT_GT(caught, 980);
}

}  // namespace
}  // namespace granflow::dem
