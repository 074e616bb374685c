// The model check: fractions within the tolerance and the worst bins.
#include "granflow/fitting/model_check.hpp"

#include <gtest/gtest.h>

#include "granflow/io/error.hpp"
#include "synthetic_profiles.hpp"

namespace granflow::fitting {
namespace {

// 101 bins on the q6-weighted truth, q6 from 0 to 1 (partially ordered ones included), I from
// 0.01 to 1; then known perturbations: the model must reproduce the exact bins exactly and count
// the perturbed ones as outside ±10 %.
TEST(ModelCheck, CountsTheBinsWithinTheToleranceAndListsTheWorst) {
  const Rheology truth = testing::synthetic_truth();
  FitData bins;
  for (int i = 0; i <= 100; ++i) {
    FitBin b;
    b.q6 = 0.01 * i;
    b.I = 0.01 * std::pow(100.0, 0.01 * i);
    b.mu = truth.mu(b.I, b.q6);
    b.phi = truth.phi(b.I, b.q6);
    b.origin = "bin " + std::to_string(i);
    bins.push_back(b);
  }
  ModelCheck exact = check_model(truth, bins);
  EXPECT_EQ(exact.mu_within, 1.0);
  EXPECT_EQ(exact.both_within, 1.0);
  EXPECT_LT(exact.worst[0].worst(), 1e-14);

  // μ_th/μ − 1 = 1/1.2 − 1 = −16.7 % (outside); 1/1.05 − 1 = −4.8 % (inside); φ off by 1/0.85 − 1.
  for (int i : {10, 50, 90}) bins[static_cast<std::size_t>(i)].mu *= 1.2;
  for (int i : {20, 60}) bins[static_cast<std::size_t>(i)].mu *= 1.05;
  bins[70].phi *= 0.85;
  bins[50].phi *= 0.8;
  ModelCheck c = check_model(truth, bins, 0.1, 3);
  EXPECT_EQ(c.n_bins, 101u);
  EXPECT_DOUBLE_EQ(c.mu_within, 98.0 / 101.0);
  EXPECT_DOUBLE_EQ(c.phi_within, 99.0 / 101.0);
  EXPECT_DOUBLE_EQ(c.both_within, 97.0 / 101.0);
  ASSERT_EQ(c.worst.size(), 3u);
  EXPECT_EQ(c.worst[0].origin, "bin 50");  // φ off by +25 %
  EXPECT_NEAR(c.worst[0].phi_error, 0.25, 1e-12);
  EXPECT_EQ(c.worst[1].origin, "bin 70");  // φ off by +17.6 %
  EXPECT_NEAR(c.worst[2].mu_error, 1 / 1.2 - 1, 1e-12);
  EXPECT_EQ(check_model(truth, bins, 0.2).both_within, 100.0 / 101.0);  // only bin 50 beyond 20 %
}

TEST(ModelCheck, NoBinsIsAnError) { EXPECT_THROW(check_model(testing::synthetic_truth(), {}), Error); }

}  // namespace
}  // namespace granflow::fitting
