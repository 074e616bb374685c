// `granflow dem` end to end on a small scene: output, provenance, checkpoints, resume, errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "../io/test_files.hpp"
#include "granflow/dem/checkpoint.hpp"
#include "granflow/dem/profile_run.hpp"
#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/io/scene.hpp"
#include "granflow/io/standard_groups.hpp"
#include "../cli/run_granflow.hpp"

namespace granflow::dem {
namespace {

using ::granflow::testing::Result;
Result granflow(const std::string& arguments, bool with_stderr = true) {
  return ::granflow::testing::run_granflow(arguments, with_stderr);
}

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string small_scene(const ::granflow::testing::ScratchFolder& folder) {
  const std::string path = folder.file("scene.toml");
  std::ofstream(path) << "[channel]\nlength = 8.0\nwidth = 5.0\n[particles]\ncount = 120\n"
                         "[run]\nsettle_time = 0.5\nmax_steady_wait = 0.5\nsets = 2\nset_time = 0.5\nsample_interval = 0.1\n"
                         "[measure]\nq6_cutoff = 1.4\n";
  return path;
}

// A background run's log (stderr not a terminal) gets a status line every --log-every wall seconds
// — with 0, one per progress report — each naming the stage, the time, the rate and the ETA.
TEST(DemCommand, LogsStatusLinesWhenNotOnATerminal) {
  ::granflow::testing::ScratchFolder folder;
  const std::string scene = small_scene(folder), out = folder.file("out.h5");
  const Result r = granflow("dem " + scene + " -o " + out + " --threads 1 --log-every 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream lines(r.output);
  std::string line;
  int status_lines = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("granflow dem: wrote", 0) == 0) continue;
    ++status_lines;
    EXPECT_THAT(line, ::testing::MatchesRegex("(settling|transient|measuring set [12]) +t = [0-9.]+ / [0-9.]+ .*"
                                              "particle-steps/s  ETA [0-9hms]+  KE .*  Q .*"));
  }
  EXPECT_GE(status_lines, 3);  // settling, transient and the sets each report at least once
}

// granflow status reads a finished run's checkpoint: its row names the run, the stage and the sets
// done; a file that is not a checkpoint is one line naming it.
TEST(DemCommand, StatusShowsWhereACheckpointedRunIs) {
  ::granflow::testing::ScratchFolder folder;
  const std::string scene = small_scene(folder), out = folder.file("out.h5");
  ASSERT_EQ(granflow("dem " + scene + " -o " + out + " --threads 1").exit_code, 0);
  const Result r = granflow("status " + out + ".checkpoint.h5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, ::testing::MatchesRegex("run +stage .*\nout +measuring +[0-9.]+ +[0-9.]+ +2/2 +- +- .*\n"
                                                "tilt \\+: .*\n"));
  const Result missing = granflow("status " + folder.file("none.h5"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.output, StartsWith("granflow: " + folder.file("none.h5")));
  EXPECT_EQ(std::count(missing.output.begin(), missing.output.end(), '\n'), 1);
}

// A run stopped before its sets may resume with other sets (number, length): the profiles have the
// new ones. Once the sets have started only the wait may change; another law is refused.
TEST(DemCommand, ResumeBeforeTheSetsMayChangeThem) {
  ::granflow::testing::ScratchFolder folder;
  const std::string scene_path = small_scene(folder), out = folder.file("out.h5");
  {
    // The run dies in its transient, leaving a checkpoint there.
    ProfileRunOptions options;
    options.checkpoint_path = out + ".checkpoint.h5";
    options.checkpoint_every = 0.25;
    options.progress_interval = 0.0;
    struct Crash {};
    options.progress = [](const Progress& g) {
      if (g.stage == "transient") throw Crash{};
    };
    EXPECT_THROW(run_profiles(io::read_scene_file(scene_path), options), Crash);
  }
  std::string text;
  {
    std::ifstream in(scene_path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string longer_sets = folder.file("longer_sets.toml");
  std::string changed = text;
  changed.replace(changed.find("sets = 2"), 8, "sets = 3");
  changed.replace(changed.find("set_time = 0.5"), 14, "set_time = 0.3");
  std::ofstream(longer_sets) << changed;
  const Result r = granflow("dem " + longer_sets + " -o " + out + " --threads 1 --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const io::Profiles p = io::read_profiles(out);
  EXPECT_EQ(p.scene.run.sets, 3);
  EXPECT_EQ(p.set_flow_rate.size(), 3);
  EXPECT_DOUBLE_EQ(p.measurement.at("set_time"), 0.3);

  // Now measured: the set length is fixed, the sets only grow, and the law never changes.
  const Result fixed = granflow("dem " + scene_path + " -o " + out + " --threads 1 --resume");
  EXPECT_EQ(fixed.exit_code, 1);
  EXPECT_THAT(fixed.output, HasSubstr("once the sets have started only run.max_steady_wait may change, and "
                                      "run.sets grow from the 3 done"));
  std::string other_law = changed;
  other_law.replace(other_law.find("count = 120"), 11, "count = 121");
  std::ofstream(folder.file("other.toml")) << other_law;
  EXPECT_EQ(granflow("dem " + folder.file("other.toml") + " -o " + out + " --threads 1 --resume").exit_code, 1);
}

TEST(DemCommand, WritesProfilesWithProvenanceAndResumes) {
  ::granflow::testing::ScratchFolder folder;
  const std::string scene = small_scene(folder), out = folder.file("out.h5");
  const Result r = granflow("dem " + scene + " -o " + out + " --threads 1 --checkpoint-every 0.25 --snapshots 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Not a terminal, and shorter than --log-every (60 s): only the summary line.
  EXPECT_THAT(r.output, StartsWith("granflow dem: wrote " + out));
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1);
  const io::Profiles p = io::read_profiles(out);
  for (const char* field : {"vx", "phi", "q6", "q6_local", "pressure", "mu", "inertial_number", "stress_xy"})
    EXPECT_TRUE(p.mean.count(field) && p.std.count(field)) << field;
  EXPECT_EQ(p.provenance.threads, 1);
  EXPECT_GT(p.provenance.particle_steps_per_second, 0.0);
  EXPECT_THAT(p.provenance.command_line, HasSubstr("--checkpoint-every 0.25"));
  EXPECT_TRUE(p.measurement.count("q6_cutoff"));
  EXPECT_TRUE(p.steady_state.has_value());
  EXPECT_TRUE(std::filesystem::exists(out + ".checkpoint.h5"));
  // One frame per file (dem/snapshot.hpp), every --snapshots time units after the tilt.
  ASSERT_TRUE(std::filesystem::is_directory(out + ".snapshots"));
  const std::string frame = std::filesystem::directory_iterator(out + ".snapshots")->path().string();
  EXPECT_THAT(frame, ::testing::MatchesRegex(".*/snapshot\\.[0-9]+\\.dump"));
  std::ifstream dump(frame);
  std::string first;
  std::getline(dump, first);
  EXPECT_EQ(first, "ITEM: TIME");  // the simulated time, then the step (LAMMPS's dump_modify time yes)

  // Resuming a finished run continues from its last checkpoint: the same profiles.
  std::filesystem::remove(out);
  const Result again = granflow("dem " + scene + " -o " + out + " --threads 1 --resume");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const io::Profiles q = io::read_profiles(out);
  for (const auto& [name, map] : p.mean)
    for (Eigen::Index i = 0; i < map.size(); ++i) {
      double a = map.data()[i], b = q.mean.at(name).data()[i];
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << name;
    }
}

TEST(DemCommand, ResumeWithoutACheckpointIsAOneLineError) {
  ::granflow::testing::ScratchFolder folder;
  const std::string scene = small_scene(folder), out = folder.file("out.h5");
  const Result r = granflow("dem " + scene + " -o " + out + " --resume");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "granflow: " + out + ".checkpoint.h5: no checkpoint to resume from\n");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(DemCommand, MissingOutputFolderIsNamed) {
  ::granflow::testing::ScratchFolder folder;
  const Result r = granflow("dem " + small_scene(folder) + " -o /nonexistent/out.h5");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "granflow: /nonexistent/out.h5: the output folder does not exist\n");
}

}  // namespace
}  // namespace granflow::dem
