// Fit data from a profiles file: bins, positions, the free surface, and the errors.
#include "granflow/fitting/profile_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../io/test_files.hpp"
#include "granflow/fitting/bin_selection.hpp"
#include "granflow/fitting/rheology_fit.hpp"
#include "granflow/io/error.hpp"
#include "synthetic_profiles.hpp"

namespace granflow::fitting {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(FreeSurface, IsWherePhiFallsToHalfItsLargestValue) {
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(6, 0.5, 5.5);
  Eigen::VectorXd phi(6);
  phi << 0.6, 0.6, 0.6, 0.4, 0.1, 0.0;
  // Half of 0.6 is 0.3, crossed between y = 3.5 (0.4) and 4.5 (0.1): 3.5 + (0.4 − 0.3)/(0.4 − 0.1).
  EXPECT_DOUBLE_EQ(free_surface_height(y, phi, 1.0), 3.5 + 1.0 / 3.0);
  phi << 0.6, 0.6, 0.6, 0.6, 0.6, 0.5;  // full to the top: the top edge
  EXPECT_DOUBLE_EQ(free_surface_height(y, phi, 1.0), 6.0);
  phi << 0.6, 0.6, 0.2, 0.0, 0.4, std::nan("");  // a dense bin above a gap counts (searched from the top)
  EXPECT_DOUBLE_EQ(free_surface_height(y, phi, 1.0), 4.5 + 0.1 / 0.4);
  phi.setZero();
  EXPECT_EQ(free_surface_height(y, phi, 1.0), 0.0);
}

TEST(ProfileData, BinsCarryTheFieldsAndPositions) {
  io::Profiles p = testing::synthetic_profiles();
  FitData bins = profile_bins(p, "p.h5");
  ASSERT_EQ(bins.size(), 300u);
  // Column-major over (iz, iy): bin [10][3] is entry 3 × 30 + 10.
  const FitBin& b = bins[3 * 30 + 10];
  EXPECT_EQ(b.I, p.mean["inertial_number"](10, 3));
  EXPECT_EQ(b.mu, p.mean["mu"](10, 3));
  EXPECT_EQ(b.phi, p.mean["phi"](10, 3));
  EXPECT_EQ(b.q6, p.mean["q6"](10, 3));
  EXPECT_EQ(*b.mu_std, 0.01);
  EXPECT_EQ(*b.phi_std, 0.004);
  EXPECT_EQ(b.height, 10.5);
  const double phi_top = p.mean["phi"](23, 3);
  const double H = 23.5 + (phi_top - 0.5 * p.mean["phi"].col(3).maxCoeff()) / phi_top;
  EXPECT_NEAR(b.depth, H - 10.5, 1e-12);
  EXPECT_NEAR(b.wall_distance, 0.5 * p.scene.channel.width - 1.5, 1e-12) << "the sidewalls at z = ±W/2";
  EXPECT_EQ(b.where(), "p.h5 bin [10][3] (y = 10.5, z = -1.5)");
  EXPECT_EQ(b.source, "p.h5");
}

TEST(ProfileData, SyntheticChannelIsSelectedAsDocumented) {
  BinSelection s = select_bins(profile_bins(testing::synthetic_profiles(), "p.h5"), SelectionRules{});
  std::vector<std::size_t> counts;
  for (const RuleCount& r : s.dropped) counts.push_back(r.count);
  EXPECT_THAT(counts, ElementsAre(60, 30, 0, 10, 0, 68));
  EXPECT_EQ(s.disordered.size(), 80u);
  EXPECT_EQ(s.ordered.size(), 52u);
  EXPECT_EQ(s.flowing.size(), 200u);
}

TEST(ProfileData, FileRoundTripFitsTheTruth) {
  granflow::testing::ScratchFolder dir;
  io::write_profiles(dir.file("p.h5"), testing::synthetic_profiles());
  BinSelection s = select_bins(read_fit_data(dir.file("p.h5")), SelectionRules{});
  std::vector<StateFit> fits = fit_rheology({{"disordered", s.disordered}, {"ordered", s.ordered}}, {});
  const Rheology truth = testing::synthetic_truth();
  for (Parameter p : kParameters) {
    EXPECT_NEAR(value_of(fits[0].parameters, p), value_of(truth.disordered, p), 1e-8 * value_of(truth.disordered, p));
    EXPECT_NEAR(value_of(fits[1].parameters, p), value_of(truth.ordered, p), 1e-8 * value_of(truth.ordered, p));
  }
  EXPECT_NEAR(fits[0].parameters.q6, 0.05, 1e-14);  // a mean of 80 equal values, rounding only
  EXPECT_NEAR(fits[1].parameters.q6, 0.97, 1e-14);
}

TEST(ProfileData, FileWithoutQ6IsAnError) {
  try {
    profile_bins(testing::synthetic_profiles(false), "p.h5");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "p.h5: has no /mean/q6 and /std/q6; the fit needs the order parameter q6 to tell ordered from disordered bins");
  }
}

TEST(ProfileData, NegativeValuesAreErrorsExceptI) {
  io::Profiles p = testing::synthetic_profiles();
  p.mean["inertial_number"](4, 2) = -0.01;  // a bin shearing backwards: kept, then not flowing
  EXPECT_EQ(profile_bins(p, "p.h5")[2 * 30 + 4].I, -0.01);
  p.mean["phi"](4, 2) = -0.1;
  EXPECT_THAT([&] { profile_bins(p, "p.h5"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("p.h5 bin [4][2] (y = 4.5, z = -2.5): /mean/phi = -0.100000 is negative")));
  p.mean["phi"](4, 2) = 0.5;
  p.std["mu"](4, 2) = -0.1;
  EXPECT_THAT([&] { profile_bins(p, "p.h5"); }, ::testing::ThrowsMessage<Error>(HasSubstr("/std/mu = -0.100000 is negative")));
}

}  // namespace
}  // namespace granflow::fitting
