// The validation thresholds on the shipped paper-scale DEM profiles, each predicted with
// its own scene and q6 map and the shipped continuum-measure fit (data/rheology/fitted_continuum.json,
// made by `make rheology` from the shipped training profiles): relative L2 error of vx over the
// cross-section at most 10 % for the disordered case (μpw = 1e-4) and 20 % for μpw = 0.15; the
// flow rate within 10 % for the disordered case and 20 % at μpw = 0.15. These are in-sample: they
// check the fit, not a prediction (the held-out checks are the validation and leave-one-out
// tests). At μpw = 0.15 the measured error is −18 % against a band of σ = 7 % of Q
// (`validate --band`): the band carries the parameters' uncertainty, not the error of the
// model's form, and the form — parameters linear in q6 between a disordered law and the ordered
// law of the β = 22° crystal — is too slow for this run's partly ordered centre (q6 0.2–0.4), so
// the band is no test there, as it is not for the disordered plug (σ ≈ 1 %, error +7 %).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "../io/test_files.hpp"
#include "run_granflow.hpp"

namespace {

namespace fs = std::filesystem;
using ::granflow::testing::run_granflow;

const std::string kData = GRANFLOW_SOURCE_DATA;

struct Case {
  const char* profile;
  double max_vx_error;
  double max_flow_rate_error;
  friend void PrintTo(const Case& c, std::ostream* os) { *os << c.profile << ", vx error <= " << c.max_vx_error; }
};

class ShippedValidation : public ::testing::TestWithParam<Case> {};

TEST_P(ShippedValidation, MeetsTheThresholds) {
  const std::string profile = kData + "/profiles/" + GetParam().profile;
  const auto r =
      run_granflow("validate " + profile + " --rheology " + kData + "/rheology/fitted_continuum.json --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_LE(j["vx_rel_l2"].get<double>(), GetParam().max_vx_error);
  EXPECT_LE(std::abs(j["flow_rate_rel_error"].get<double>()), GetParam().max_flow_rate_error);
}

INSTANTIATE_TEST_SUITE_P(PaperEndCases, ShippedValidation,
                         ::testing::Values(Case{"paper_b28_n4500_l10_mupw0.0001.h5", 0.10, 0.10},
                                           Case{"paper_b28_n4500_l10_mupw0.15.h5", 0.20, 0.20}),
                         [](const auto& param_info) {
                           return param_info.param.max_vx_error < 0.15 ? std::string("Disordered")
                                                                       : std::string("HighWallFriction");
                         });

// Every held-out profile (data/profiles/validation) is predicted, with the fit's wall ratio and at
// ± its standard error: the solver must reach each scene with its own q6 map. The μpw = 0.1,
// N = 4500 map at μw = (0.897 − 0.036) μpw is where Newton once failed from ε = 1e-7 to 1e-8 (and
// CVODE after it, in two minutes); the continuation's shorter steps reach it.
TEST(ShippedValidation, EveryHeldOutSceneIsPredicted) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(kData + "/profiles/validation")) {
    if (e.path().extension() != ".h5") continue;
    ++n;
    const auto r = run_granflow("validate " + e.path().string() + " --rheology " + kData +
                                    "/rheology/fitted_continuum.json --json",
                                false);
    ASSERT_EQ(r.exit_code, 0) << e.path() << ": " << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["outcome"], "flowing") << e.path();
    // The ± μw solves ran wherever the walls carry a measurable stress (μpw ≥ 0.01).
    EXPECT_EQ(j["flow_rate_wall_error"].is_number(), j["dem_wall_friction"].is_number()) << e.path();
  }
  EXPECT_GE(n, 5u);  // μpw = 0.01, 0.05, 0.1, N = 3000 and β = 26°
}

// The .h5 files of a folder whose names start with one of the prefixes, sorted, each after a space
// (the Makefile's sorted wildcards).
std::string profiles_in(const std::string& folder, const std::vector<std::string>& prefixes) {
  std::vector<std::string> paths;
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    for (const std::string& prefix : prefixes)
      if (name.rfind(prefix, 0) == 0 && e.path().extension() == ".h5") paths.push_back(e.path().string());
  }
  std::sort(paths.begin(), paths.end());
  std::string joined;
  for (const auto& p : paths) joined += " " + p;
  return joined;
}

// The training set of `make rheology`: the steady paper-scale runs and their N and β variations;
// and the later states whose beds calibrate A.
std::string training_profiles() { return profiles_in(kData + "/profiles", {"paper_", "height_", "incline_"}); }
std::string later_profiles() { return profiles_in(kData + "/profiles/later", {""}); }

// Refitting the shipped training data as `make rheology` does reproduces the shipped files (their
// rheology parameters to 1e-6, the nonlocal amplitude to its fit's tolerance).
class ShippedFit : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedFit, IsReproducible) {
  granflow::testing::ScratchFolder dir;
  const std::string measure = GetParam();
  const std::string shipped = kData + "/rheology/" + (measure == "invariant" ? "fitted.json" : "fitted_continuum.json");
  const auto r =
      run_granflow("fit" + training_profiles() + " --share I0,b --measure " + measure + " -o " + dir.file("r.json") +
                   " --nonlocal-profiles" + later_profiles());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream a(shipped), b(dir.file("r.json"));
  const nlohmann::json expected = nlohmann::json::parse(a), refitted = nlohmann::json::parse(b);
  EXPECT_EQ(refitted["friction_measure"], measure);
  for (const char* state : {"disordered", "ordered"})
    for (const char* p : {"mu_s", "mu_m", "I0", "phi_max", "a", "b", "q6"}) {
      const double e = expected[state][p].get<double>(), f = refitted[state][p].get<double>();
      EXPECT_NEAR(f, e, 1e-6 * std::abs(e)) << state << "." << p;
    }
  // the nonlocal amplitude, to its fit's parameter tolerance (10⁻³ relative)
  ASSERT_TRUE(expected.contains("nonlocal") && refitted.contains("nonlocal"));
  const double e = expected["nonlocal"]["amplitude"].get<double>(), f = refitted["nonlocal"]["amplitude"].get<double>();
  EXPECT_NEAR(f, e, 1e-3 * e);
}

INSTANTIATE_TEST_SUITE_P(BothMeasures, ShippedFit, ::testing::Values("invariant", "continuum"));

}  // namespace
