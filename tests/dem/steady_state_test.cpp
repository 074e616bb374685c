#include "granflow/dem/steady_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace granflow::dem {
namespace {

// A flow that accelerates as v(t) = v∞ (1 − x), x = exp(−t/τ), with 0.2 % noise. The regression
// slope over [t − W, t] is that of the window centre, so the relative drift of v is (W/τ) x/(1 − x)
// and that of the kinetic energy ∝ v² twice as large, with x taken at t − W/2. It reaches 2 % at
// 2 (W/τ) x/(1 − x) = 0.02 (W = 100, τ = 100): t = W/2 + τ ln 101 = 511.5. The noise moves the
// slope by ≈ 0.03 % of the mean (σ/√(Σ(t − t̄)²) · W), i.e. the crossing by ≈ 2 time units: ±15 is
// far outside it. At the crossing v is still (ε/2) τ/W = 1 % short of v∞ (steady_state.hpp).
TEST(SteadyState, AnAcceleratingFlowBecomesSteadyWhenTheDriftFallsBelowTheThreshold) {
  SteadyStateCriterion c;  // window 100, 2 %
  SteadyStateDetector detector(c);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.002);
  const double v_inf = 20.0, tau = 100.0;
  double became_steady = -1.0;
  for (double t = 0.0; t <= 1500.0; t += 0.5) {
    double v = v_inf * (1.0 - std::exp(-t / tau));
    detector.add({t, 0.5 * v * v * (1.0 + noise(rng)), v * (1.0 + noise(rng))});
    if (became_steady < 0.0 && detector.steady()) became_steady = t;
  }
  EXPECT_GT(became_steady, 511.5 - 15.0);
  EXPECT_LT(became_steady, 511.5 + 15.0);
}

TEST(SteadyState, NoiseAloneIsSteadyAndAStaticBedToo) {
  SteadyStateDetector detector({});
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (double t = 0.0; t <= 110.0; t += 0.5) detector.add({t, 3.0 * (1.0 + noise(rng)), 2.0 * (1.0 + noise(rng))});
  EXPECT_TRUE(detector.steady());
  SteadyStateDetector bed({});
  for (double t = 0.0; t <= 110.0; t += 0.5) bed.add({t, 1e-9 * std::exp(-t), 1e-6 * std::exp(-t)});
  EXPECT_TRUE(bed.steady());
}

TEST(SteadyState, ShorterThanAWindowIsNeverSteady) {
  SteadyStateDetector detector({});
  for (double t = 0.0; t < 99.0; t += 0.5) detector.add({t, 1.0, 1.0});
  EXPECT_FALSE(detector.steady());
  detector.add({100.0, 1.0, 1.0});
  EXPECT_TRUE(detector.steady());
}

}  // namespace
}  // namespace granflow::dem
