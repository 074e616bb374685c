// granflow dem --snapshots killed with SIGKILL in the middle of its frames: the folder holds
// only whole frames, and the resumed run leaves exactly the frames of an uninterrupted run (the
// frames past the checkpoint written again, not appended twice), with no temporary left.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../cli/run_granflow.hpp"
#include "../io/test_files.hpp"
#include "hostile_files.hpp"

namespace granflow::testing {
namespace {

namespace fs = std::filesystem;

// Settle, tilt, 4 time units of flow: 20 frames at one every 0.2.
constexpr const char* kScene =
    "[channel]\nlength = 8.0\nwidth = 5.0\n[particles]\ncount = 120\n"
    "[run]\nsettle_time = 2\nmax_steady_wait = 0\nsets = 1\nset_time = 2\n";
constexpr int kFrames = 20;

std::string dem(const std::string& scene, const std::string& output) {
  return "dem " + quoted(scene) + " -o " + quoted(output) + " --snapshots 0.2 --threads 1 --checkpoint-every 1000";
}

// The folder's files by name, with their contents.
std::map<std::string, std::string> files_of(const std::string& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(folder)) files[entry.path().filename().string()] = contents(entry.path());
  return files;
}

// Whether a file is one whole LAMMPS dump frame: its atom count and exactly that many rows of
// 14 columns (dem/snapshot.hpp), ending with a newline.
bool whole_frame(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::size_t atoms = 0, rows = 0;
  // ITEM: TIME, time, ITEM: TIMESTEP, step, ITEM: NUMBER OF ATOMS, count, box (4 lines), ITEM: ATOMS
  for (int k = 0; k < 11 && std::getline(in, line); ++k)
    if (k == 5) atoms = std::stoul(line);
  while (std::getline(in, line)) {
    std::istringstream row(line);
    int columns = 0;
    for (std::string word; row >> word;) ++columns;
    if (columns != 14) return false;
    ++rows;
  }
  return atoms > 0 && rows == atoms && text.back() == '\n';
}

// Whether a process still runs (a zombie, killed but not yet reaped by its new parent, does not).
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string pid_text, name, state;
  return stat >> pid_text >> name >> state && state != "Z";
}

TEST(SnapshotFrames, AKilledRunLeavesWholeFramesAndItsResumeTheUninterruptedOnes) {
  ScratchFolder dir;
  std::ofstream(dir.file("s.toml")) << kScene;
  const Result reference = run_granflow(dem(dir.file("s.toml"), dir.file("a.h5")));
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  const std::map<std::string, std::string> expected = files_of(dir.file("a.h5.snapshots"));
  ASSERT_EQ(expected.size(), std::size_t(kFrames));
  for (const auto& [name, text] : expected) EXPECT_TRUE(whole_frame(text)) << name;

  // The same run, killed (no chance to clean up) once a few frames are out.
  const std::string command = std::string(GRANFLOW_BINARY) + " " + dem(dir.file("s.toml"), dir.file("b.h5")) +
                              " > /dev/null 2>&1 & echo $!";
  FILE* pipe = popen(command.c_str(), "r");
  long pid = 0;
  ASSERT_EQ(fscanf(pipe, "%ld", &pid), 1);
  pclose(pipe);
  const std::string folder = dir.file("b.h5.snapshots");
  auto frames = [&] { return fs::exists(folder) ? std::distance(fs::directory_iterator(folder), {}) : 0; };
  for (int k = 0; k < 4000 && frames() < 4; ++k) usleep(2000);
  ASSERT_EQ(kill(static_cast<pid_t>(pid), SIGKILL), 0);
  for (int k = 0; k < 1000 && alive(static_cast<pid_t>(pid)); ++k) usleep(2000);
  const std::map<std::string, std::string> left = files_of(folder);
  EXPECT_LT(left.size(), expected.size()) << "the run ended before it was killed";
  for (const auto& [name, text] : left)
    if (name.starts_with("snapshot.")) EXPECT_TRUE(whole_frame(text)) << name << " is a partial frame";
    else EXPECT_THAT(name, ::testing::MatchesRegex("\\.snapshot\\.[0-9]+\\.dump\\.tmp\\.[0-9]+"));  // a temporary at most

  const Result resumed = run_granflow(dem(dir.file("s.toml"), dir.file("b.h5")) + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(files_of(folder), expected);  // the same frames, byte for byte, and nothing else
}

}  // namespace
}  // namespace granflow::testing
