// `granflow fit` end to end: a profiles file written by io::write_profiles in the DEM format is
// fitted by the binary; exit codes, printed rules and counts, the table, the JSON, the errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../io/test_files.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/fitting/rheology_fit.hpp"
#include "synthetic_profiles.hpp"
#include "../cli/run_granflow.hpp"

namespace granflow::fitting {
namespace {

using ::granflow::testing::Result;
Result run(const std::string& arguments, bool with_stderr = true) {
  return ::granflow::testing::run_granflow(arguments, with_stderr);
}

using ::testing::HasSubstr;

void expect_truth(const RheologyFile& f, double relative) {
  const Rheology truth = testing::synthetic_truth();
  for (Parameter p : kParameters) {
    EXPECT_NEAR(value_of(f.rheology.disordered, p), value_of(truth.disordered, p), relative * value_of(truth.disordered, p))
        << parameter_name(p);
    EXPECT_NEAR(value_of(f.rheology.ordered, p), value_of(truth.ordered, p), relative * value_of(truth.ordered, p))
        << parameter_name(p);
  }
}

TEST(FitCommand, FitsAProfilesFileEndToEnd) {
  granflow::testing::ScratchFolder dir;
  io::write_profiles(dir.file("p.h5"), testing::synthetic_profiles());
  Result r = run("fit " + dir.file("p.h5") + " -o " + dir.file("r.json") + " --check");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Each rule with its count (synthetic_profiles.hpp documents them).
  EXPECT_THAT(r.output, HasSubstr("bins: 300 from 1 input"));
  EXPECT_THAT(r.output, HasSubstr("dropped       60  undefined"));
  EXPECT_THAT(r.output, HasSubstr("dropped       30  not flowing: I < 0.001"));
  EXPECT_THAT(r.output, HasSubstr("dropped        0  near the base: centre less than 1 above y = 0"));
  EXPECT_THAT(r.output, HasSubstr("dropped       10  near the free surface"));
  EXPECT_THAT(r.output, HasSubstr("dropped       68  partially ordered"));
  EXPECT_THAT(r.output, HasSubstr("fitted        80  disordered: q6 < 0.2"));
  EXPECT_THAT(r.output, HasSubstr("fitted        52  ordered: q6 > 0.93"));
  // Table I layout: q̄6 then the six parameters.
  EXPECT_THAT(r.output, HasSubstr("state       q6     mu_s              mu_m              I0"));
  EXPECT_THAT(r.output, HasSubstr("disordered  0.050  0.3800 ± 0.0000"));
  EXPECT_THAT(r.output, HasSubstr("ordered     0.970  0.3300 ± 0.0000"));
  // The model check: the partially ordered bins follow the q6 interpolation exactly.
  EXPECT_THAT(r.output, HasSubstr("on 200 flowing bins: within ±10%: mu 100.0%, phi 100.0%, both 100.0%"));
  RheologyFile f = read_rheology_file(dir.file("r.json"));
  expect_truth(f, 1e-8);
  EXPECT_EQ(*f.disordered_fit.n_points, 80);
  EXPECT_EQ(*f.ordered_fit.n_points, 52);
  EXPECT_EQ(f.ordered_fit.standard_error.size(), 6u);
}

// Partially ordered bins are not fitted, so perturbing them leaves the fit exact and the check
// counts them: 20 of the 200 flowing bins with μ 15 % high, 10 of those also with φ 12 % low.
TEST(FitCommand, CheckCountsPartiallyOrderedBinsOffTheModel) {
  granflow::testing::ScratchFolder dir;
  io::Profiles p = testing::synthetic_profiles();
  int perturbed = 0;
  for (Eigen::Index i = 3; i < 23 && perturbed < 20; ++i) {  // the z = -2.5 and 2.5 columns are partially ordered
    for (Eigen::Index k : {2, 7}) {
      if (perturbed == 20) break;
      p.mean["mu"](i, k) *= 1.15;
      if (perturbed % 2 == 0) p.mean["phi"](i, k) *= 0.88;
      ++perturbed;
    }
  }
  io::write_profiles(dir.file("p.h5"), p);
  Result r = run("fit " + dir.file("p.h5") + " -o " + dir.file("r.json") + " --check --worst 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("on 200 flowing bins: within ±10%: mu 90.0%, phi 95.0%, both 90.0%"));
  // μ_th/μ − 1 = 1/1.15 − 1 = −13.0 %, φ_th/φ − 1 = 1/0.88 − 1 = +13.6 %.
  EXPECT_THAT(r.output, HasSubstr("-13.0%"));
  EXPECT_THAT(r.output, HasSubstr("13.6%"));
  expect_truth(read_rheology_file(dir.file("r.json")), 1e-8);
}

TEST(FitCommand, SharesI0AndBAndTakesThresholdFlagsAndCsv) {
  granflow::testing::ScratchFolder dir;
  io::write_profiles(dir.file("p.h5"), testing::synthetic_profiles());
  std::ofstream(dir.file("extra.csv")) << "I,mu,phi,q6,mu_std,phi_std\n0.3,0.5,0.5,0.5,0.01,0.004\n";
  Result r = run("fit " + dir.file("p.h5") + " " + dir.file("extra.csv") + " -o " + dir.file("r.json") +
                 " --share I0,b --surface-exclusion 3 --I-floor 0.05 --ordered-q6-min 0.9 --disordered-q6-max 0.3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bins: 301 from 2 inputs"));
  EXPECT_THAT(r.output, HasSubstr("not flowing: I < 0.05"));
  EXPECT_THAT(r.output, HasSubstr("near the free surface: centre less than 3 below it"));
  EXPECT_THAT(r.output, HasSubstr("shared with the other state: I0 b"));
  EXPECT_THAT(r.output, HasSubstr("ordered: q6 > 0.9"));
  RheologyFile f = read_rheology_file(dir.file("r.json"));
  expect_truth(f, 1e-8);
  EXPECT_EQ(f.rheology.disordered.I0, f.rheology.ordered.I0);
  EXPECT_THAT(f.ordered_fit.shared, ::testing::ElementsAre("I0", "b"));
}

TEST(FitCommand, ProfilesWithoutQ6AreAnErrorAndNothingIsWritten) {
  granflow::testing::ScratchFolder dir;
  io::write_profiles(dir.file("p.h5"), testing::synthetic_profiles(false));
  Result r = run("fit " + dir.file("p.h5") + " -o " + dir.file("r.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "granflow: " + dir.file("p.h5") +
                          ": has no /mean/q6 and /std/q6; the fit needs the order parameter q6 to tell ordered from "
                          "disordered bins\n");
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
}

TEST(FitCommand, BadInputsAreOneLineErrors) {
  granflow::testing::ScratchFolder dir;
  std::ofstream(dir.file("bad.csv")) << "I,mu,phi,q6\n0.1,0.4,0.6,0.1\n0.2,-0.4,0.6,0.1\n";
  Result bad = run("fit " + dir.file("bad.csv") + " -o " + dir.file("r.json"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.output, "granflow: " + dir.file("bad.csv") + ":3: mu = -0.4 is negative\n");

  std::ofstream(dir.file("few.csv")) << "I,mu,phi,q6\n0.1,0.4,0.6,0.1\n0.2,0.45,0.58,0.1\n0.3,0.5,0.57,0.1\n"
                                        "0.4,0.52,0.56,0.1\n0.1,0.3,0.66,0.95\n";
  Result few = run("fit " + dir.file("few.csv") + " -o " + dir.file("r.json"));
  EXPECT_EQ(few.exit_code, 1);
  EXPECT_THAT(few.output, HasSubstr("granflow: ordered: 1 bins selected, a fit needs at least 4"));

  std::ofstream(dir.file("flat.csv")) << "I,mu,phi,q6\n0.1,0.4,0.6,0.1\n0.1,0.41,0.6,0.1\n0.1,0.4,0.61,0.1\n"
                                         "0.1,0.42,0.6,0.1\n";
  Result flat = run("fit " + dir.file("flat.csv") + " -o " + dir.file("r.json"));
  EXPECT_THAT(flat.output, HasSubstr("disordered: all 4 bins have the same I = 0.1"));

  EXPECT_THAT(run("fit " + dir.file("flat.csv") + " -o r.json --share mu_m").output, HasSubstr("mu_m cannot be shared"));
  EXPECT_THAT(run("fit " + dir.file("flat.csv") + " -o r.json --robust l1").output, HasSubstr("unknown loss 'l1'"));
  EXPECT_THAT(run("fit " + dir.file("flat.csv") + " -o r.json --variance-pool 0").output,
              HasSubstr("--variance-pool must be >= 1 (got 0)"));
  EXPECT_EQ(run("fit " + dir.file("missing.h5") + " -o r.json").output, "granflow: " + dir.file("missing.h5") + ": no such file\n");
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
}

TEST(FitCommand, FallbackFillsAStateWithoutBinsAndTheMeasureIsRecorded) {
  // Only the disordered bins (q6 < 0.2) are kept: the ordered state takes Table I's parameters.
  granflow::testing::ScratchFolder dir;
  io::Profiles p = testing::synthetic_profiles();
  p.mean["q6"] = p.mean["q6"].cwiseMin(0.1);
  io::write_profiles(dir.file("p.h5"), p);
  const std::string table1 = GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json";
  Result without = run("fit " + dir.file("p.h5") + " -o " + dir.file("r.json"));
  EXPECT_EQ(without.exit_code, 1);
  EXPECT_THAT(without.output, HasSubstr("ordered: 0 bins selected, a fit needs at least 4"));
  Result r = run("fit " + dir.file("p.h5") + " --fallback " + table1 + " -o " + dir.file("r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("ordered: 0 bins, fewer than a fit needs (4): parameters from " + table1));
  RheologyFile f = read_rheology_file(dir.file("r.json"));
  const RheologyFile paper = read_rheology_file(table1);
  for (Parameter q : kParameters) EXPECT_EQ(value_of(f.rheology.ordered, q), value_of(paper.rheology.ordered, q));
  EXPECT_TRUE(f.ordered_fit.standard_error.empty());
  EXPECT_EQ(f.measure, FrictionMeasure::invariant);
}

TEST(FitCommand, ContinuumMeasureNeedsTheStresses) {
  granflow::testing::ScratchFolder dir;
  io::Profiles p = testing::synthetic_profiles();
  p.mean.erase("stress_xz"), p.std.erase("stress_xz");
  io::write_profiles(dir.file("p.h5"), p);
  Result r = run("fit " + dir.file("p.h5") + " --measure continuum -o " + dir.file("r.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("the continuum friction measure needs phi, vx, shear_rate, stress_xy and stress_xz"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
  Result bad = run("fit " + dir.file("p.h5") + " --measure deviatoric -o " + dir.file("r.json"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("unknown friction measure 'deviatoric' (choose invariant or continuum)"));
}

// The continuum measure on a profile with sliding walls writes the wall law that follows the flow:
// K* from its bulk bins, f from its wall bins, in the form asked for (an unknown one is refused).
TEST(FitCommand, ContinuumFitWritesTheLateralStressWallLaw) {
  granflow::testing::ScratchFolder dir;
  const std::string profile = GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.15.h5";
  Result r = run("fit " + profile + " --share I0,b --measure continuum --no-nonlocal -o " + dir.file("r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("wall law that follows the flow (wall_law = \"lateral_stress\")"));
  EXPECT_THAT(r.output, HasSubstr("K* (linear_I,"));
  const RheologyFile f = read_rheology_file(dir.file("r.json"));
  ASSERT_TRUE(f.rheology.lateral_stress_ratio && f.wall_sliding_fraction);
  const LateralStressRatio& law = *f.rheology.lateral_stress_ratio;
  EXPECT_EQ(law.form, LateralStressForm::linear_I);
  EXPECT_EQ(law.k[0], law.k[2]);
  EXPECT_GT(law.n_bins, 50u);
  // K* of a dense flow lies between 0.5 and 1.2 over its I (data/wall_check/wall_law.md: 0.68–0.98 by scene)
  EXPECT_GT(law.at(law.I_max, 0.0), 0.5);
  EXPECT_LT(law.at(law.I_min, 0.0), 1.2);
  EXPECT_EQ(f.wall_sliding_fraction->n_bins, f.wall_friction_ratio->n_bins);
  Result bad = run("fit " + profile + " --measure continuum --no-nonlocal --lateral-stress-form cubic -o " +
                   dir.file("s.json"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("--lateral-stress-form"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("s.json")));
}

TEST(FitCommand, HelpListsTheFlags) {
  Result r = run("fit --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--disordered-q6-max", "--ordered-q6-min", "--I-floor", "--base-exclusion",
                           "--surface-exclusion", "--share", "--robust", "--check", "--covariance", "--variance-pool",
                           "--lateral-stress-form"})
    EXPECT_THAT(r.output, HasSubstr(flag));
}

}  // namespace
}  // namespace granflow::fitting
