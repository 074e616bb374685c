// The whole pipeline on a tiny scene, through the binary: dem → fit → predict → validate.
// A 300-particle layer on a 6 × 6 channel flows disordered, so the ordered state takes the
// paper's parameters (--fallback); the point is that every stage reads what the one before wrote.
// Four time units after a 10-unit start the layer still accelerates: its shear stress is below
// the steady tan β P by the inertia term, so μ(I) fitted to it lies low and the steady continuum
// flows faster (measured: +330 % in flow rate). Accuracy is tested on the shipped steady
// paper-scale runs (shipped_validation_test); here the prediction must only be of the same kind:
// flowing, faster than the transient DEM, and within an order of magnitude.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../io/test_files.hpp"
#include "run_granflow.hpp"

namespace {

using ::granflow::testing::run_granflow;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;

TEST(EndToEnd, TinySceneThroughDemFitPredictValidate) {
  granflow::testing::ScratchFolder dir;
  const std::string scene = dir.file("tiny.toml");
  std::ofstream(scene) << "[channel]\nlength = 6.0\nwidth = 6.0\ninclination_deg = 24.0\nwall_friction = 0.0\n"
                          "[particles]\ncount = 300\n"
                          "[run]\nsettle_time = 10.0\nmax_steady_wait = 0.0\nsets = 2\nset_time = 2.0\nsample_interval = 0.1\n";
  const std::string profiles = dir.file("tiny.h5"), rheology = dir.file("tiny.json"), field = dir.file("field.h5");
  auto dem = run_granflow("dem " + scene + " -o " + profiles + " --threads 1");
  ASSERT_EQ(dem.exit_code, 0) << dem.output;
  auto fit = run_granflow("fit " + profiles + " --measure continuum --fallback " GRANFLOW_SOURCE_DATA
                          "/rheology/mandal_khakhar_table1.json -o " + rheology);
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  // Too few ordered bins for a fit (how many depends on the q6 cut-off): the fallback's parameters.
  EXPECT_THAT(fit.output, ContainsRegex("\nordered: [0-3] bins, fewer than a fit needs \\(4\\): parameters from"));
  auto predict = run_granflow("predict " + scene + " --rheology " + rheology + " --q6 " + profiles + " -o " + field);
  ASSERT_EQ(predict.exit_code, 0) << predict.output;
  EXPECT_TRUE(std::filesystem::exists(field));
  auto validate = run_granflow("validate " + profiles + " --rheology " + rheology + " --json", false);
  ASSERT_EQ(validate.exit_code, 0) << validate.output;
  const nlohmann::json j = nlohmann::json::parse(validate.output);
  EXPECT_GT(j["flowing_bins"].get<int>(), 20);
  EXPECT_GT(j["flow_rate_rel_error"].get<double>(), 0.0);
  EXPECT_LT(j["flow_rate_rel_error"].get<double>(), 9.0);
}

}  // namespace
