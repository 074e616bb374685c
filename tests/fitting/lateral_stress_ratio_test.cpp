// The lateral stress ratio of fitting/lateral_stress_ratio.hpp: recovery of a known K*(I, q6), the
// honesty of its standard errors over many noisy data sets, its I range, the bins a profile
// gives, and the fits it refuses.
#include "granflow/fitting/lateral_stress_ratio.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "granflow/io/error.hpp"
#include "granflow/fitting/friction_measure.hpp"
#include "synthetic_profiles.hpp"

namespace granflow::fitting {
namespace {

constexpr double kQ6Disordered = 0.08, kQ6Ordered = 0.96;
// The law of data/wall_check/wall_law.md's shipped scenes, rounded.
const std::array<double, 4> kTruth = {0.82, -0.11, 1.14, -0.97};

double weight(double q6) { return (q6 - kQ6Disordered) / (kQ6Ordered - kQ6Disordered); }

double true_ratio(double I, double q6) {
  const double w = weight(q6);
  return (1.0 - w) * (kTruth[0] + kTruth[1] * I) + w * (kTruth[2] + kTruth[3] * I);
}

// n bins of two inputs over I in [0.1, 0.6] and q6 from disordered through partly ordered to
// ordered; K* with Gaussian noise of std sigma, and the bin's std a 4-set sample std of it.
LateralStressBins noisy_bins(std::mt19937& rng, int n, double sigma) {
  std::normal_distribution<double> normal(0.0, 1.0);
  LateralStressBins bins;
  for (int i = 0; i < n; ++i) {
    const double I = 0.1 + 0.5 * (i % 25) / 24.0;
    const double q6 = std::array{0.05, 0.1, 0.5, 0.93, 0.97}[std::size_t(i % 5)];
    double sum = 0.0, sum2 = 0.0;
    for (int s = 0; s < 4; ++s) {
      const double x = sigma * 2.0 * normal(rng);  // a set's value: the 4-set mean has std sigma
      sum += x, sum2 += x * x;
    }
    const double mean = sum / 4.0;
    bins.I.push_back(I);
    bins.q6.push_back(q6);
    bins.ratio.push_back(true_ratio(I, q6) + mean);
    bins.ratio_std.push_back(std::sqrt((sum2 - 4.0 * mean * mean) / 3.0) / 2.0);  // std of the mean
    bins.source.push_back(i < n / 2 ? "a.h5" : "b.h5");
  }
  return bins;
}

TEST(LateralStressRatio, RecoversAKnownLawWithoutNoise) {
  std::mt19937 rng(1);
  LateralStressBins bins = noisy_bins(rng, 200, 0.01);
  for (std::size_t i = 0; i < bins.size(); ++i) bins.ratio[i] = true_ratio(bins.I[i], bins.q6[i]);
  const LateralStressRatio law = fit_lateral_stress_ratio(bins, kQ6Disordered, kQ6Ordered);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(law.k[k], kTruth[k], 1e-12) << kLateralStressParameters[k];
  EXPECT_LT(law.rms, 1e-12);
  EXPECT_EQ(law.n_bins, 200u);
  EXPECT_DOUBLE_EQ(law.I_min, 0.1);
  EXPECT_DOUBLE_EQ(law.I_max, 0.6);
  EXPECT_NEAR(law.at(0.3, weight(0.5)), true_ratio(0.3, 0.5), 1e-12);
  // Outside its fitted I the law is held at the ends of the range.
  EXPECT_NEAR(law.at(2.0, 1.0), law.at(0.6, 1.0), 1e-15);
  EXPECT_NEAR(law.at(0.0, 0.0), law.at(0.1, 0.0), 1e-15);
}

// The reported standard errors against the spread of the estimates over 400 data sets whose bin
// stds are 4-set sample stds, as in the DEM profiles: the ratio of spread to the mean reported
// error within 20 % (the Monte Carlo error of a std from 400 samples is 3.5 %; the pooled
// variance of 8 bins keeps the weights' own scatter to ≈ 14 %, pooled_variance.hpp).
TEST(LateralStressRatio, StandardErrorsMatchTheSpreadOverDataSets) {
  std::mt19937 rng(7);
  constexpr int kSets = 400;
  std::array<double, 4> sum{}, sum2{}, reported{};
  for (int r = 0; r < kSets; ++r) {
    const LateralStressRatio law = fit_lateral_stress_ratio(noisy_bins(rng, 250, 0.02), kQ6Disordered, kQ6Ordered);
    for (std::size_t k = 0; k < 4; ++k) {
      sum[k] += law.k[k], sum2[k] += law.k[k] * law.k[k];
      reported[k] += std::sqrt(law.covariance(Eigen::Index(k), Eigen::Index(k))) / kSets;
    }
  }
  for (std::size_t k = 0; k < 4; ++k) {
    const double mean = sum[k] / kSets, spread = std::sqrt(sum2[k] / kSets - mean * mean);
    EXPECT_NEAR(mean, kTruth[k], 4.0 * spread / std::sqrt(double(kSets))) << kLateralStressParameters[k];
    EXPECT_NEAR(spread / reported[k], 1.0, 0.2) << kLateralStressParameters[k];
  }
}

TEST(LateralStressRatio, RefusesTooFewBinsAndOneState) {
  std::mt19937 rng(3);
  LateralStressBins few = noisy_bins(rng, 5, 0.01);
  EXPECT_THROW(fit_lateral_stress_ratio(few, kQ6Disordered, kQ6Ordered), Error);
  LateralStressBins one_state = noisy_bins(rng, 100, 0.01);
  for (double& q6 : one_state.q6) q6 = kQ6Disordered;  // w = 0 everywhere: the ordered line is free
  EXPECT_THROW(fit_lateral_stress_ratio(one_state, kQ6Disordered, kQ6Ordered), Error);
}

// The bins of a profile: the bulk columns only (centres ≥ 2 d from the walls at ±5: |z| ≤ 2.5,
// 6 of the 10 columns), flowing, more than 1 d above the base (y ≥ 1.5) and below the surface
// (y ≈ 23.95, so y ≤ 22.5): 6 × 22 bins, each K* = −σzz/P_h.
TEST(LateralStressRatio, ProfileBinsAreTheFlowingBulk) {
  io::Profiles p = testing::synthetic_profiles();
  p.scene.channel.width = 10.0;
  const io::SectionMap P_h = hydrostatic_pressure(p);
  for (Eigen::Index i = 0; i < Eigen::Index(p.ny()); ++i)
    for (Eigen::Index k = 0; k < Eigen::Index(p.nz()); ++k) {
      p.mean["stress_zz"](i, k) = -(0.7 + 0.02 * std::abs(p.z[k])) * P_h(i, k);
      p.std["stress_zz"](i, k) = 0.01;
      p.mean["vx"](i, k) = p.y[i];
      p.mean["shear_rate"](i, k) = 1.0;
      p.mean["stress_xy"](i, k) = -0.5 * P_h(i, k);
    }
  LateralStressBins bins;
  bins.add(p, "synthetic.h5");
  EXPECT_EQ(bins.size(), 6u * 22u);
  for (std::size_t b = 0; b < bins.size(); ++b) {
    EXPECT_GE(bins.ratio[b], 0.7 - 1e-12);  // 0.7 + 0.02 |z| with |z| ≤ 2.5: no wall column
    EXPECT_LE(bins.ratio[b], 0.75 + 1e-12);
    EXPECT_GE(bins.I[b], 1e-3);
    EXPECT_EQ(bins.source[b], "synthetic.h5");
  }
  p.mean.erase("stress_zz");
  EXPECT_THROW(bins.add(p, "synthetic.h5"), Error);
}

}  // namespace
}  // namespace granflow::fitting
