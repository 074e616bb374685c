// granflow plot renders PNG figures from profiles, fields and rheology files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../io/test_files.hpp"
#include "synthetic_profiles.hpp"

namespace {

int run(const std::string& arguments) {
  int status = std::system((std::string(GRANFLOW_BINARY) + " " + arguments + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic + 1, 3) == "PNG" && std::filesystem::file_size(path) > 5000;
}

TEST(Plot, DrawsEveryFigureOfThePaper) {
  granflow::testing::ScratchFolder dir;
  auto profiles = granflow::testing::synthetic_profiles();
  granflow::io::write_profiles(dir.file("p.h5"), profiles);
  granflow::io::write_field(dir.file("f.h5"), granflow::testing::synthetic_field(profiles));
  const std::string table1 = GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json";
  const std::string out = dir.file("figures");
  ASSERT_EQ(run("plot profiles " + dir.file("p.h5") + " --field " + dir.file("f.h5") + " -o " + out), 0);
  ASSERT_EQ(run("plot section " + dir.file("p.h5") + " --field " + dir.file("f.h5") + " -o " + out), 0);
  ASSERT_EQ(run("plot rheology " + dir.file("p.h5") + " --rheology " + table1 + " -o " + out), 0);
  for (const char* name : {"centreline_profiles", "cross_section", "rheology_mu_phi_I", "rheology_parity"}) {
    EXPECT_TRUE(is_png(out + "/" + name + ".png")) << name;
    EXPECT_TRUE(std::filesystem::exists(out + "/" + name + ".gp")) << name;  // the script to re-draw it
  }
}

TEST(Plot, MismatchedFieldCountIsAnError) {
  granflow::testing::ScratchFolder dir;
  auto profiles = granflow::testing::synthetic_profiles();
  granflow::io::write_profiles(dir.file("p.h5"), profiles);
  granflow::io::write_field(dir.file("f.h5"), granflow::testing::synthetic_field(profiles));
  EXPECT_EQ(run("plot profiles " + dir.file("p.h5") + " " + dir.file("p.h5") + " --field " + dir.file("f.h5") +
                " -o " + dir.file("x")),
            1);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x/centreline_profiles.png")));
}

}  // namespace
