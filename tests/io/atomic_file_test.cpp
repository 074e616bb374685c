#include "granflow/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "granflow/io/error.hpp"
#include "granflow/io/profiles_file.hpp"
#include "test_files.hpp"

namespace granflow::io {
namespace {

std::string contents(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, CompletedWriteAppearsUnderTheTargetName) {
  granflow::testing::ScratchFolder dir;
  write_atomically(dir.file("out.txt"), [](const std::string& tmp) { std::ofstream(tmp) << "done"; });
  EXPECT_EQ(contents(dir.file("out.txt")), "done");
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(AtomicFile, InterruptedWriteLeavesNoFileAndKeepsTheOldOne) {
  granflow::testing::ScratchFolder dir;
  auto crash = [](const std::string& tmp) {
    std::ofstream(tmp) << "half a fi";
    throw Error("disk full");
  };
  EXPECT_THROW(write_atomically(dir.file("new.txt"), crash), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("new.txt")));
  EXPECT_EQ(dir.entries(), 0u);  // the temporary is gone too

  std::ofstream(dir.file("old.txt")) << "previous result";
  EXPECT_THROW(write_atomically(dir.file("old.txt"), crash), Error);
  EXPECT_EQ(contents(dir.file("old.txt")), "previous result");
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(AtomicFile, InterruptedHdf5WriteLeavesNoFile) {
  granflow::testing::ScratchFolder dir;
  // A profile whose std map is missing fails after validation starts: nothing may appear.
  Profiles p;
  p.y = Eigen::VectorXd::Zero(2);
  p.z = Eigen::VectorXd::Zero(2);
  p.mean["vx"] = SectionMap::Zero(2, 2);
  EXPECT_THROW(write_profiles(dir.file("p.h5"), p), Error);
  EXPECT_EQ(dir.entries(), 0u);
  // A writer that dies half-way through the HDF5 file leaves no target either.
  EXPECT_THROW(write_atomically(dir.file("q.h5"),
                                [](const std::string& tmp) {
                                  Hdf5Writer out(tmp, "profiles", kProfilesFormatVersion);
                                  out.write("/grid/y", Eigen::VectorXd::Zero(10).eval());
                                  throw Error("killed");
                                }),
               Error);
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(AtomicFile, MissingFolderIsNamed) {
  try {
    write_atomically("/nonexistent-folder/out.h5", [](const std::string&) {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent-folder/out.h5: folder /nonexistent-folder does not exist");
  }
}

}  // namespace
}  // namespace granflow::io
