// End-to-end checks of the granflow command: exit codes and the one-line messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>

#include "../io/test_files.hpp"
#include "granflow/io/profiles_file.hpp"
#include "run_granflow.hpp"

namespace {

using ::granflow::testing::Result;
Result run(const std::string& arguments, bool with_stderr = true) {
  return ::granflow::testing::run_granflow(arguments, with_stderr);
}

using ::testing::HasSubstr;

TEST(Cli, HelpListsEveryCommand) {
  Result r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* command : {"dem", "fit", "predict", "validate", "plot", "demo", "average"})
    EXPECT_THAT(r.output, HasSubstr(command));
}

TEST(Cli, EachCommandHasHelpWithItsContractArguments) {
  EXPECT_THAT(run("dem --help").output, HasSubstr("--output"));
  EXPECT_THAT(run("fit --help").output, HasSubstr("profiles"));
  Result predict = run("predict --help");
  EXPECT_EQ(predict.exit_code, 0);
  EXPECT_THAT(predict.output, HasSubstr("--rheology"));
  EXPECT_THAT(predict.output, HasSubstr("--q6"));
  Result validate = run("validate --help");
  EXPECT_THAT(validate.output, HasSubstr("--json"));
  EXPECT_THAT(validate.output, HasSubstr("--max-error"));
  EXPECT_EQ(run("demo --help").exit_code, 0);
}

TEST(Cli, UnknownCommandIsAUsageError) {
  Result r = run("simulate");
  EXPECT_EQ(r.exit_code, 64);
  EXPECT_THAT(r.output, HasSubstr("simulate"));
  EXPECT_EQ(run("").exit_code, 64);
}

TEST(Cli, MissingRequiredArgumentIsAUsageError) {
  Result r = run("predict scene.toml");
  EXPECT_EQ(r.exit_code, 64);
  EXPECT_THAT(r.output, HasSubstr("--rheology"));
}

TEST(Cli, MissingFileIsNamedInOneLine) {
  Result r = run("dem /nonexistent/scene.toml -o out.h5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "granflow: /nonexistent/scene.toml: cannot open scene file\n");
}

TEST(Cli, BadSceneIsNamedInOneLine) {
  granflow::testing::ScratchFolder dir;
  std::ofstream(dir.file("bad.toml")) << "[channel]\nwidth = -10\n";
  Result r = run("predict " + dir.file("bad.toml") + " --rheology x.json -o f.h5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "granflow: " + dir.file("bad.toml") +
                          ": channel.width = -10 is outside its allowed range (0, inf)\n");
}

TEST(Cli, BadRheologyFileIsNamed) {
  granflow::testing::ScratchFolder dir;
  std::ofstream(dir.file("ok.toml")) << "";
  Result r = run("predict " + dir.file("ok.toml") + " --rheology " + dir.file("none.json") + " -o f.h5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "granflow: " + dir.file("none.json") + ": cannot open rheology file\n");
}


// The new choices and ranges are checked before any work, in one line naming the option.
TEST(Cli, BadNonlocalFormAndSetRangeAreNamed) {
  Result fit = run("fit " GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.0001.h5 --nonlocal-form quick -o x.json");
  EXPECT_EQ(fit.exit_code, 1);
  EXPECT_EQ(fit.output, "granflow: fit: --nonlocal-form / --fluidity-base: 'quick' is not one of steady, dynamic\n");
  Result amplitude = run("fit " GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.0001.h5 --nonlocal-amplitude-form "
                         "steep -o x.json");
  EXPECT_EQ(amplitude.exit_code, 1);
  EXPECT_EQ(amplitude.output, "granflow: fit: --nonlocal-amplitude-form: nonlocal amplitude form \"steep\" is not one of "
                              "uniform, linear_q6\n");
  Result skipped = run("fit " GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.0001.h5 -o x.json --no-nonlocal "
                       "--nonlocal-amplitude-form linear_q6");
  EXPECT_EQ(skipped.exit_code, 1);
  EXPECT_EQ(skipped.output, "granflow: fit: --nonlocal-profiles and --nonlocal-amplitude-form shape the nonlocal "
                            "amplitude's fit, which --no-nonlocal skips\n");
  {
    granflow::testing::ScratchFolder dir;
    granflow::io::Profiles no_order = granflow::io::read_profiles(GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.15.h5");
    for (const char* name : {"q6", "q6_local", "q6_noise_floor", "q6_local_noise_floor", "q6_excluded_fraction"})
      no_order.mean.erase(name), no_order.std.erase(name);
    const std::string path = dir.file("no_q6.h5");
    granflow::io::write_profiles(path, no_order);
    Result orderless = run("fit " GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.0001.h5 -o " + dir.file("x.json") +
                           " --nonlocal-profiles " + path);
    EXPECT_EQ(orderless.exit_code, 1);
    EXPECT_EQ(orderless.output, "granflow: fit: --nonlocal-profiles " + path +
                                    " has no q6 map, which the prediction of its bed needs\n");
  }
  Result transient = run("fit " GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.0001.h5 -o x.json "
                         "--nonlocal-profiles " GRANFLOW_SOURCE_DATA "/profiles/transient/paper_b28_n4500_l10_mupw0.1.h5");
  EXPECT_EQ(transient.exit_code, 1);
  EXPECT_EQ(transient.output, "granflow: fit: --nonlocal-profiles " GRANFLOW_SOURCE_DATA
                              "/profiles/transient/paper_b28_n4500_l10_mupw0.1.h5 is not a steady state; its creep cannot "
                              "calibrate A\n");
  Result sets = run("average " GRANFLOW_SOURCE_DATA "/runs/paper_b28_n4500_l10_mupw0.15.h5.checkpoint.h5 --sets 3- -o y.h5");
  EXPECT_EQ(sets.exit_code, 1);
  EXPECT_EQ(sets.output, "granflow: --sets must be FIRST-LAST or K, sets counted from 1 (got \"3-\")\n");
}

}  // namespace
