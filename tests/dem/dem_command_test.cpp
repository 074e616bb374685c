// `granflow dem` end to end on a small scene: output, provenance, checkpoints, resume, errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../io/test_files.hpp"
#include "granflow/dem/checkpoint.hpp"
#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/standard_groups.hpp"

namespace granflow::dem {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

struct Result {
  int exit_code;
  std::string output;
};

Result granflow(const std::string& arguments) {
  const std::string command = std::string(GRANFLOW_BINARY) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

std::string small_scene(const ::granflow::testing::ScratchFolder& folder) {
  const std::string path = folder.file("scene.toml");
  std::ofstream(path) << "[channel]\nlength = 8.0\nwidth = 5.0\n[particles]\ncount = 120\n"
                         "[run]\nsettle_time = 0.5\nsets = 1\nset_time = 0.5\n";
  return path;
}

TEST(DemCommand, WritesTheFinalStateWithProvenanceAndResumes) {
  ::granflow::testing::ScratchFolder folder;
  const std::string scene = small_scene(folder), out = folder.file("out.h5");
  const Result r = granflow("dem " + scene + " -o " + out + " --threads 1 --checkpoint-every 0.25 --snapshots 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Not a terminal: only the summary line.
  EXPECT_THAT(r.output, StartsWith("granflow dem: wrote " + out));
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1);
  LoadedCheckpoint final_state = read_checkpoint(out);
  EXPECT_EQ(final_state.simulation.particles().size(), 120u);
  io::Hdf5Reader in(out, kCheckpointFormat, kCheckpointVersion);
  const io::Provenance p = io::read_provenance_group(in);
  EXPECT_EQ(p.threads, 1);
  EXPECT_GT(p.particle_steps_per_second, 0.0);
  EXPECT_THAT(p.command_line, HasSubstr("--checkpoint-every 0.25"));
  EXPECT_TRUE(std::filesystem::exists(out + ".checkpoint.h5"));
  // Two snapshots of 120 particles plus the base, LAMMPS dump frames.
  std::ifstream dump(out + ".snapshots.dump");
  std::string first;
  std::getline(dump, first);
  EXPECT_EQ(first, "ITEM: TIMESTEP");

  // Resuming a finished run continues from its last checkpoint: the same final state.
  std::filesystem::remove(out);
  const Result again = granflow("dem " + scene + " -o " + out + " --threads 1 --resume");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  LoadedCheckpoint resumed = read_checkpoint(out);
  EXPECT_EQ(resumed.simulation.particles().x, final_state.simulation.particles().x);
  EXPECT_EQ(resumed.simulation.time(), final_state.simulation.time());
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
