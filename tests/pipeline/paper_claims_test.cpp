// The centre-line measures behind the paper-claims table (pipeline/paper_claims.hpp) on made
// profiles whose answers are known: an exact Bagnold profile with slip has no deviation and a
// linear one a known one; uniform n(y) has no layering, n alternating between 0 and 2 has
// coefficient of variation 1; the ordering front is the highest bin with q6 ≥ 0.5; the claims of
// the shipped data come out with one row per claim and its verdict rule.
#include <gtest/gtest.h>

#include <cmath>

#include "granflow/io/profiles_file.hpp"
#include "granflow/pipeline/paper_claims.hpp"
#include "granflow/pipeline/shipped_data.hpp"

namespace granflow::pipeline {
namespace {

// A 40 d deep layer (bins of 1 d, two columns at z = ±0.5) with vx(y), φ 0.55, n(y) and q6(y).
io::Profiles layer(const std::function<double(double)>& vx, const std::function<double(double)>& n,
                   const std::function<double(double)>& q6) {
  io::Profiles p;
  const int ny = 42;
  p.y.resize(ny);
  p.z = Eigen::Vector2d(-0.5, 0.5);
  for (int i = 0; i < ny; ++i) p.y[i] = i + 0.5;
  for (const char* name : {"vx", "phi", "q6"}) p.mean[name] = io::SectionMap::Constant(ny, 2, NAN);
  for (int i = 0; i < ny; ++i) {
    if (p.y[i] > 40.0) continue;  // above the top (40)
    p.mean["vx"].row(i).setConstant(vx(p.y[i]));
    p.mean["phi"].row(i).setConstant(0.55);
    p.mean["q6"].row(i).setConstant(q6(p.y[i]));
  }
  const int fine = 40 * 20;
  p.fine_y.resize(fine);
  p.fine_number_density.resize(fine, 2);
  for (int i = 0; i < fine; ++i) {
    p.fine_y[i] = 0.05 * (i + 0.5);
    p.fine_number_density.row(i).setConstant(n(p.fine_y[i]));
  }
  return p;
}

TEST(PaperClaims, BagnoldLayeringAndFrontOfMadeProfiles) {
  const auto bagnold = [](double y) { return 3.0 + 0.2 * (std::pow(40.0, 1.5) - std::pow(40.0 - y, 1.5)); };
  const auto uniform = [](double) { return 1.0; };
  const auto disordered = [](double) { return 0.1; };
  const CentreLineMeasures b = centre_line_measures(layer(bagnold, uniform, disordered));
  EXPECT_DOUBLE_EQ(b.top, 40.0);
  EXPECT_EQ(b.fixed_bed, 0.0);  // slides at the base
  EXPECT_LT(b.bagnold_deviation, 1e-12);
  EXPECT_LT(b.layering, 1e-12);
  EXPECT_EQ(b.ordering_front, 0.0);
  EXPECT_NEAR(b.max_vx, bagnold(39.5), 1e-12);

  // A linear profile v = y is not Bagnold: the best v0 + c s(y) leaves a residual of a few per cent.
  const CentreLineMeasures linear = centre_line_measures(layer([](double y) { return y; }, uniform, disordered));
  EXPECT_GT(linear.bagnold_deviation, 0.01);

  // n alternating 0, 2 between fine bins: mean 1, standard deviation 1.
  const auto layered = [](double y) { return int(std::floor(y / 0.05)) % 2 == 0 ? 0.0 : 2.0; };
  // q6 ordered from y = 10 to 25, disordered above: the front is the bin at 24.5.
  const auto ordered_band = [](double y) { return y > 10.0 && y < 25.0 ? 0.95 : 0.1; };
  const CentreLineMeasures o = centre_line_measures(layer(bagnold, layered, ordered_band));
  EXPECT_NEAR(o.layering, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(o.ordering_front, 24.5);
  EXPECT_DOUBLE_EQ(o.mid_layer_q6, 0.95);
  EXPECT_NEAR(o.surface_q6, 0.1, 1e-12);
}

// On the shipped data: one row per claim, each naming its figure, its number and its rule.
TEST(PaperClaims, ShippedDataGiveEveryClaimARow) {
  const ShippedData data = read_shipped_data(GRANFLOW_SOURCE_DATA);
  fitting::RheologyFile fit;
  fit.rheology.disordered = {0.08, 0.38, 0.73, 0.38, 0.59, 0.18, 1.18};
  fit.rheology.ordered = {0.94, 0.33, 0.56, 0.38, 0.67, 0.08, 1.18};
  fitting::ModelCheck check;
  check.n_bins = 100, check.mu_within = 1.0, check.phi_within = 1.0, check.both_within = 1.0;
  const std::vector<PaperClaim> claims = paper_claims(data.steady, fit, check, check);
  EXPECT_EQ(claims.size(), 13u);
  for (const PaperClaim& c : claims) {
    EXPECT_FALSE(c.source.empty());
    EXPECT_FALSE(c.measured.empty()) << c.claim;
    EXPECT_FALSE(c.rule.empty()) << c.claim;
  }
  // Table I's own values reproduce its own claims.
  EXPECT_EQ(claims[10].verdict, Verdict::reproduced) << claims[10].claim;
  EXPECT_EQ(claims[11].verdict, Verdict::reproduced) << claims[11].claim;
  EXPECT_EQ(claims[12].verdict, Verdict::reproduced) << claims[12].claim;
  // The frictionless plug is the Bagnold profile (its deviation is measured, not assumed).
  EXPECT_EQ(claims[0].verdict, Verdict::reproduced) << claims[0].measured;
}

}  // namespace
}  // namespace granflow::pipeline
