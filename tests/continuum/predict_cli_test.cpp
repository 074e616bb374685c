// granflow predict end to end: exit codes, the field written (or not), the printed summary.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../io/test_files.hpp"
#include "granflow/io/field_file.hpp"
#include "../cli/run_granflow.hpp"

namespace {

using ::granflow::testing::Result;
Result run(const std::string& arguments, bool with_stderr = true) {
  return ::granflow::testing::run_granflow(arguments, with_stderr);
}

using ::testing::HasSubstr;

const std::string kRheology = GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json";

std::string scene(const granflow::testing::ScratchFolder& dir, const std::string& text) {
  std::string path = dir.file("scene.toml");
  std::ofstream(path) << text;
  return path;
}

TEST(PredictCommand, WritesTheFieldAndPrintsTheSummary) {
  granflow::testing::ScratchFolder dir;
  std::string s = scene(dir, "[channel]\nwall_friction = 0.1\n[continuum]\nny = 40\nnz = 10\n");
  Result r = run("predict " + s + " --rheology " + kRheology + " -o " + dir.file("field.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* line : {"outcome", "height H", "flow rate", "surface centre velocity", "wall slip", "fixed-bed height",
                           "Newton iterations", "continuation steps", "run time"})
    EXPECT_THAT(r.output, HasSubstr(line));
  granflow::io::Field f = granflow::io::read_field(dir.file("field.h5"));
  EXPECT_EQ(f.map("vx").rows(), 40);
  EXPECT_EQ(f.map("vx").cols(), 10);
  EXPECT_EQ(f.notes.at("outcome"), "flowing");
  EXPECT_GT(f.attributes.at("flow_rate"), 0.0);
  EXPECT_GT(f.attributes.at("height"), 35.0);  // from the 9000 particles of the default scene
  EXPECT_EQ(f.wall.at("left_stress").size(), 40);
  EXPECT_THAT(f.provenance.command_line, HasSubstr("predict"));
}

TEST(PredictCommand, UniformQ6ValueIsUsed) {
  granflow::testing::ScratchFolder dir;
  std::string s = scene(dir, "[continuum]\nny = 16\nnz = 4\nheight = 20.0\nwall_condition = \"frictionless\"\n");
  Result r = run("predict " + s + " --rheology " + kRheology + " --q6 0.5 -o " + dir.file("field.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_DOUBLE_EQ(granflow::io::read_field(dir.file("field.h5")).map("q6")(3, 2), 0.5);
}

TEST(PredictCommand, NoSteadyStateExitsNonZeroAndWritesNothing) {
  granflow::testing::ScratchFolder dir;
  std::string s = scene(dir, "[channel]\ninclination_deg = 40.0\n[continuum]\nny = 16\nnz = 4\n");
  Result r = run("predict " + s + " --rheology " + kRheology + " -o " + dir.file("field.h5"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.output, HasSubstr("no steady state"));
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;  // one line
  EXPECT_FALSE(std::filesystem::exists(dir.file("field.h5")));
  EXPECT_EQ(dir.entries(), 1u);  // only the scene: no temporary left behind
}

TEST(PredictCommand, LocalModelBreakdownIsItsOwnOutcomeAndOptIn) {
  granflow::testing::ScratchFolder dir;
  const std::string base = "[channel]\ninclination_deg = 35.9\n[continuum]\nny = 16\nnz = 4\nheight = 20.0\n"
                           "wall_condition = \"frictionless\"\n";
  Result refused = run("predict " + scene(dir, base) + " --rheology " + kRheology + " -o " + dir.file("field.h5"));
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_THAT(refused.output, HasSubstr("local model breaks down"));
  EXPECT_THAT(refused.output, HasSubstr("breakdown = \"extend\""));
  EXPECT_FALSE(std::filesystem::exists(dir.file("field.h5")));
  Result extended = run("predict " + scene(dir, base + "breakdown = \"extend\"\n") + " --rheology " + kRheology +
                        " -o " + dir.file("field.h5"));
  ASSERT_EQ(extended.exit_code, 0) << extended.output;
  granflow::io::Field f = granflow::io::read_field(dir.file("field.h5"));
  EXPECT_EQ(f.notes.at("outcome"), "local_model_breakdown");
  EXPECT_THAT(f.notes.at("outcome_detail"), HasSubstr("extension"));
  EXPECT_NEAR(f.map("phi").minCoeff(), 0.3, 1e-12);  // φ = phi_floor where the law ended
}

TEST(PredictCommand, StaticBedIsSaid) {
  granflow::testing::ScratchFolder dir;
  std::string s = scene(dir, "[channel]\ninclination_deg = 15.0\n[continuum]\nny = 16\nnz = 4\n");
  Result r = run("predict " + s + " --rheology " + kRheology + " -o " + dir.file("field.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("static_bed"));
  EXPECT_EQ(granflow::io::read_field(dir.file("field.h5")).map("vx").cwiseAbs().maxCoeff(), 0.0);
}

TEST(PredictCommand, BadQ6InputIsNamed) {
  granflow::testing::ScratchFolder dir;
  std::string s = scene(dir, "[continuum]\nny = 16\nnz = 4\n");
  Result r = run("predict " + s + " --rheology " + kRheology + " --q6 " + dir.file("none.h5") + " -o " + dir.file("f.h5"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(dir.file("none.h5")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("f.h5")));
}

}  // namespace
