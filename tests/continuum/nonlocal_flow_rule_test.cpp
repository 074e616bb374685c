// The nonlocal flow rule at a face (continuum/nonlocal_flow_rule.hpp): μ_Δ(I) solves
// I = J + D μ(J) with μ_Δ = μ(J), i.e. γ̇ = μ (g_loc(μ) + Δ); it is the local law itself at
// D = 0, I/D below yield, and its slope agrees with central differences on every branch —
// excess and deficit, below and above the law's I_floor, where μ(J) continues linearly.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum_scenes.hpp"
#include "granflow/continuum/nonlocal_flow_rule.hpp"

namespace granflow::continuum {
namespace {

LocalRheology disordered_law() { return LocalRheology::at(testing::table_one(), 0.08, 0.3); }

TEST(NonlocalFlowRule, ZeroExcessIsTheLocalLawBitForBit) {
  const LocalRheology law = disordered_law();
  for (double I : {0.0, 1e-6, 0.01, 0.3, 5.0, 1e3}) {
    double mu, slope;
    law.mu(I, mu, slope);
    const NonlocalFriction f = nonlocal_friction(I, 0.0, law);
    EXPECT_EQ(f.mu, mu) << "I = " << I;
    EXPECT_EQ(f.slope, slope) << "I = " << I;
  }
}

TEST(NonlocalFlowRule, BelowYieldTheExcessCarriesTheRate) {
  const LocalRheology law = disordered_law();
  const double D = 0.2, I = 0.5 * D * law.p.mu_s;  // D μs ≥ I: J = 0
  const NonlocalFriction f = nonlocal_friction(I, D, law);
  EXPECT_DOUBLE_EQ(f.mu, I / D);
  EXPECT_DOUBLE_EQ(f.slope, 1.0 / D);
  EXPECT_LT(f.mu, law.p.mu_s);
}

// Each (I, D) on a branch: the rate it returns is the rate asked for, to rounding, and the slope
// is the central difference with step 1e-6 I (truncation (h/L)² with L ≳ 0.1 I: ≤ 1e-8 relative).
TEST(NonlocalFlowRule, RootAndSlopeOnEveryBranch) {
  const LocalRheology law = disordered_law();
  ASSERT_LT(law.I_floor, 40.0);
  struct Point {
    double I, D;
  };
  for (const Point p : {Point{0.05, 0.02}, Point{0.4, 0.3}, Point{2.0, 1.0}, Point{0.05, -0.02}, Point{0.5, -0.2},
                        Point{60.0, 0.5}, Point{60.0, -0.5}}) {
    const NonlocalFriction f = nonlocal_friction(p.I, p.D, law);
    ASSERT_GT(f.mu, 0.0);
    double J = 0.0;  // the law's own inertial number, from μ(J) = μ_Δ
    if (f.mu > law.p.mu_s) {
      J = p.I - p.D * f.mu;
      EXPECT_NEAR(law.mu(J), f.mu, 1e-13) << "I = " << p.I << ", D = " << p.D;
    }
    EXPECT_NEAR(J + p.D * f.mu, p.I, 1e-13 * (1.0 + p.I)) << "I = " << p.I << ", D = " << p.D;
    const double h = 1e-6 * p.I;
    const double fd = (nonlocal_friction(p.I + h, p.D, law).mu - nonlocal_friction(p.I - h, p.D, law).mu) / (2.0 * h);
    EXPECT_NEAR(f.slope, fd, 1e-7 * std::abs(f.slope) + 1e-9) << "I = " << p.I << ", D = " << p.D;
  }
}

// More fluidity carries the same rate at less stress: μ_Δ falls as D grows, at fixed I.
TEST(NonlocalFlowRule, MoreFluidityCarriesLessStress) {
  const LocalRheology law = disordered_law();
  double previous = HUGE_VAL;
  for (double D : {-0.2, -0.05, 0.0, 0.05, 0.2, 1.0}) {
    const double mu = nonlocal_friction(0.3, D, law).mu;
    EXPECT_LT(mu, previous) << "D = " << D;
    previous = mu;
  }
}

}  // namespace
}  // namespace granflow::continuum
