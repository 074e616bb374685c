// granflow validate and granflow demo end to end on the shipped data.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../io/test_files.hpp"
#include "granflow/io/field_file.hpp"
#include "granflow/io/profiles_file.hpp"
#include "run_granflow.hpp"

namespace {

using ::granflow::testing::Result;
Result run(const std::string& arguments, bool with_stderr = true) {
  return ::granflow::testing::run_granflow(arguments, with_stderr);
}

using ::testing::HasSubstr;

const std::string kProfiles = GRANFLOW_SOURCE_DATA "/profiles/transient/quick_b26_n1500_mupw0.0001.h5";
const std::string kTable1 = GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json";

TEST(Validate, JsonHasTheContractsMeasures) {
  Result r = run("validate " + kProfiles + " --rheology " + kTable1 + " --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json j = nlohmann::json::parse(r.output);
  for (const char* key : {"vx_rel_l2", "centreline_rel_l2", "flow_rate_rel_error", "phi_rel_l2", "fixed_bed_dem",
                          "fixed_bed_continuum"})
    ASSERT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j["vx_rel_l2"].get<double>(), 0.0);
  EXPECT_LT(j["vx_rel_l2"].get<double>(), 1.0);
  EXPECT_GT(j["flowing_bins"].get<int>(), 50);
  // A file written before the sets' flow rates were kept has no DEM flow-rate error.
  EXPECT_TRUE(j["flow_rate_dem_error"].is_null());
}

// The DEM's own flow-rate error is the standard error of the mean over the file's sets.
TEST(Validate, DemFlowRateErrorIsTheStandardErrorOverTheSets) {
  const std::string profiles = GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.15.h5";
  Result r = run("validate " + profiles + " --rheology " + kTable1 + " --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Eigen::VectorXd sets = granflow::io::read_profiles(profiles).set_flow_rate;
  ASSERT_GE(sets.size(), 2);
  const double mean = sets.mean();
  const double sd = std::sqrt((sets.array() - mean).square().sum() / double(sets.size() - 1));
  EXPECT_NEAR(nlohmann::json::parse(r.output)["flow_rate_dem_error"].get<double>(),
              sd / std::sqrt(double(sets.size())) / mean, 1e-12);
}

TEST(Validate, MaxErrorFailsWithItsOwnExitCode) {
  Result r = run("validate " + kProfiles + " --rheology " + kTable1 + " --max-error 1e-6");
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_THAT(r.output, HasSubstr("exceeds --max-error"));
  EXPECT_EQ(run("validate " + kProfiles + " --rheology " + kTable1 + " --max-error 10").exit_code, 0);
}

// --q6-source closure predicts from the scene alone: an order error where the DEM's own map has
// only its interpolation's; a file without a closure, and an unknown source, are named.
TEST(Validate, Q6SourceClosureScoresTheOrderMap) {
  const std::string shipped = GRANFLOW_SOURCE_DATA "/rheology/fitted_continuum.json";
  const std::string profiles = GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.15.h5";
  Result dem = run("validate " + profiles + " --rheology " + shipped + " --json", false);
  Result closure = run("validate " + profiles + " --rheology " + shipped + " --q6-source closure --json", false);
  ASSERT_EQ(dem.exit_code, 0) << dem.output;
  ASSERT_EQ(closure.exit_code, 0) << closure.output;
  const double dem_rms = nlohmann::json::parse(dem.output)["q6_rms"].get<double>();
  const double closure_rms = nlohmann::json::parse(closure.output)["q6_rms"].get<double>();
  EXPECT_LT(dem_rms, 0.03);
  EXPECT_GT(closure_rms, 0.1);
  EXPECT_LT(closure_rms, 0.4);
  Result none = run("validate " + profiles + " --rheology " + kTable1 + " --q6-source closure");
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_THAT(none.output, HasSubstr("no order_closure section"));
  Result bad = run("validate " + profiles + " --rheology " + shipped + " --q6-source map");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("--q6-source must be dem or closure"));
}

// predict --order-branches: the shipped closure from the ordered and the disordered start, both
// flow rates in the field; refused before any solve without the stress_ratio closure.
TEST(Predict, OrderBranchesReportsTheSteadyStatesOfBothStarts) {
  const std::string shipped = GRANFLOW_SOURCE_DATA "/rheology/fitted_continuum.json";
  const std::string scene = GRANFLOW_SOURCE_DATA "/scenes/paper_b28_n4500_l10_mupw0.15.toml";
  granflow::testing::ScratchFolder dir;
  const std::string field = dir.file("field.h5");
  Result r = run("predict " + scene + " --rheology " + shipped + " --no-band --order-branches -o " + field, false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("steady states            one: flow rate"));
  const granflow::io::Field f = granflow::io::read_field(field);
  const double ordered = f.attributes.at("flow_rate_from_ordered_start");
  const double disordered = f.attributes.at("flow_rate_from_disordered_start");
  EXPECT_NEAR(ordered, disordered, 1e-3 * disordered);
  EXPECT_NEAR(ordered, f.attributes.at("flow_rate"), 1e-3 * ordered);
  EXPECT_EQ(f.notes.at("order_steady_states"), "one");
  Result given = run("predict " + scene + " --rheology " + shipped + " --q6 0.5 --order-branches -o " + field);
  EXPECT_EQ(given.exit_code, 1);
  EXPECT_THAT(given.output, HasSubstr("--order-branches needs the stress_ratio order closure"));
}

// --set overrides a key of the profile's stored scene, checked like a scene file.
TEST(Validate, SetOverridesTheProfilesScene) {
  const std::string profiles = GRANFLOW_SOURCE_DATA "/profiles/transient/quick_b26_n1500_mupw0.1.h5";
  Result coarse = run("validate " + profiles + " --rheology " + kTable1 + " --set continuum.ny=12 --set continuum.nz=4 --json", false);
  Result fine = run("validate " + profiles + " --rheology " + kTable1 + " --json", false);
  ASSERT_EQ(coarse.exit_code, 0) << coarse.output;
  ASSERT_EQ(fine.exit_code, 0) << fine.output;
  EXPECT_NE(nlohmann::json::parse(coarse.output)["flow_rate_continuum"], nlohmann::json::parse(fine.output)["flow_rate_continuum"]);
  Result bad = run("validate " + profiles + " --rheology " + kTable1 + " --set continuum.ny=-2");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("with --set continuum.ny=-2: continuum.ny"));
}

TEST(Validate, MissingProfilesFileIsNamed) {
  Result r = run("validate /nonexistent.h5 --rheology " + kTable1);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "granflow: /nonexistent.h5: no such file\n");
}

// The profile's own wall friction in validate is what fit measures on it, and the flow-rate error
// from the wall ratio's standard error grows in proportion to it (two solves at r ± σr; the flow
// rate is smooth in μw, so doubling σr from 0.02 doubles the error to within 10 %).
TEST(Validate, WallRatioErrorIsCarriedToTheFlowRate) {
  granflow::testing::ScratchFolder dir;
  const std::string profiles = GRANFLOW_SOURCE_DATA "/profiles/transient/quick_b26_n1500_mupw0.1.h5";
  const std::string shipped = GRANFLOW_SOURCE_DATA "/rheology/fitted_continuum.json";
  Result fit = run("fit " + profiles + " --measure continuum --share I0,b --fallback " + shipped + " -o " +
                   dir.file("own.json"));
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  std::ifstream own_file(dir.file("own.json"));
  const double own_ratio = nlohmann::json::parse(own_file)["wall_friction_ratio"]["value"].get<double>();

  auto validate_with_error = [&](double standard_error, const std::string& name) {
    std::ifstream in(shipped);
    nlohmann::json rheology = nlohmann::json::parse(in);
    rheology["wall_friction_ratio"]["stderr"] = standard_error;
    const std::string path = dir.file(name);
    std::ofstream(path) << rheology.dump();
    Result r = run("validate " + profiles + " --rheology " + path + " --json", false);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output);
  };
  const nlohmann::json narrow = validate_with_error(0.02, "narrow.json"), wide = validate_with_error(0.04, "wide.json");
  EXPECT_NEAR(narrow["dem_wall_friction"].get<double>(), 0.1 * own_ratio, 1e-12);
  const double e1 = narrow["flow_rate_wall_error"].get<double>(), e2 = wide["flow_rate_wall_error"].get<double>();
  EXPECT_GT(e1, 0.0);
  EXPECT_NEAR(e2 / e1, 2.0, 0.2);
  // The flow-rate error with the profile's own μw is the error of a rheology file whose wall ratio
  // is the profile's own; with the shipped ratio (another one) the error differs.
  std::ifstream in(shipped);
  nlohmann::json own_wall = nlohmann::json::parse(in);
  own_wall["wall_friction_ratio"]["value"] = own_ratio;
  std::ofstream(dir.file("own_wall.json")) << own_wall.dump();
  Result same = run("validate " + profiles + " --rheology " + dir.file("own_wall.json") + " --json", false);
  ASSERT_EQ(same.exit_code, 0) << same.output;
  const double own_error = narrow["flow_rate_error_own_wall"].get<double>();
  EXPECT_NEAR(own_error, nlohmann::json::parse(same.output)["flow_rate_rel_error"].get<double>(), 1e-9);
  EXPECT_GT(std::abs(own_error - narrow["flow_rate_rel_error"].get<double>()), 1e-3);
  // The frictionless-wall profile has no sliding wall bins: neither number exists.
  Result r = run("validate " + kProfiles + " --rheology " + shipped + " --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_TRUE(j["dem_wall_friction"].is_null());
  EXPECT_TRUE(j["flow_rate_wall_error"].is_null());
  EXPECT_TRUE(j["flow_rate_error_own_wall"].is_null());
}

TEST(Fit, ProfilesWrittenByTheDemMeasurementFitEndToEnd) {
  granflow::testing::ScratchFolder dir;
  const std::string other = GRANFLOW_SOURCE_DATA "/profiles/transient/quick_b26_n1500_mupw0.1.h5";
  Result r = run("fit " + kProfiles + " " + other + " -o " + dir.file("r.json") + " --check");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.file("r.json")));
  EXPECT_THAT(r.output, HasSubstr("disordered: q6 < 0.2"));
  EXPECT_THAT(r.output, HasSubstr("model check (q6-weighted rheology) on 250 flowing bins"));
}

TEST(Fit, AnUnknownOrderClosureFormIsNamedBeforeAnyWork) {
  granflow::testing::ScratchFolder dir;
  Result r = run("fit " + kProfiles + " -o " + dir.file("r.json") + " --order-closure tanh");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("unknown order closure form \"tanh\" (wall_nucleation or stress_ratio)"));
  EXPECT_EQ(r.output.find("bins:"), std::string::npos) << "refused before the profiles are read";
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
}

TEST(Demo, RunsThePipelineAndWritesTheFigures) {
  granflow::testing::ScratchFolder dir;
  // The demo writes into ./granflow-demo; run it from the scratch folder.
  Result r = granflow::testing::run_granflow("demo", true, dir.file(""));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string& output = r.output;
  EXPECT_THAT(output, HasSubstr("the paper's Table I"));
  EXPECT_THAT(output, HasSubstr("vx L2"));
  // the later steady state of a shipped flow, validated in its own table (held out in time)
  EXPECT_THAT(output, HasSubstr("validation on later steady states of the shipped flows"));
  EXPECT_THAT(output, HasSubstr("paper_b28_n4500_l10_mupw0.15_sets21-25"));
  for (const char* name : {"centreline_profiles.png", "rheology_mu_phi_I.png", "rheology_parity.png",
                           "rheology_mu_phi_I_continuum.png", "rheology_parity_continuum.png"})
    EXPECT_TRUE(std::filesystem::exists(dir.file("granflow-demo/") + name)) << name;
}

}  // namespace
