// granflow plot renders PNG figures from profiles, fields, rheology files and flow histories.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "../io/test_files.hpp"
#include "run_granflow.hpp"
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

// The lines of data block $name of a figure's gnuplot script, as numbers per row.
std::vector<std::vector<double>> data_block(const std::string& script_path, const std::string& name) {
  std::ifstream in(script_path);
  std::vector<std::vector<double>> rows;
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside) {
      inside = line.rfind("$" + name + " << EOD", 0) == 0;
      continue;
    }
    if (line == "EOD") break;
    std::istringstream fields(line);
    rows.emplace_back(std::istream_iterator<double>(fields), std::istream_iterator<double>());
  }
  return rows;
}

// The history figure counts time from the tilt, draws the sets' part of the history thick and
// marks the first observation at or after the steady time; without a history it is one line.
TEST(Plot, FlowHistoryMarksTheSteadyTimeAndTheSets) {
  granflow::testing::ScratchFolder dir;
  auto profiles = granflow::testing::synthetic_profiles();
  granflow::io::write_profiles(dir.file("none.h5"), profiles);
  const double tilt = 30.0;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(201, tilt, tilt + 100.0);  // every 0.5
  profiles.history = {{"time", t},
                      {"kinetic_energy", t.array() - tilt},
                      {"flow_velocity", (1.0 - (-(t.array() - tilt) / 20.0).exp()).matrix()}};
  profiles.measurement["tilt_time"] = tilt;
  profiles.measurement["steady_state_time"] = 40.2;  // after the tilt
  profiles.measurement["measurement_start"] = tilt + 50.0;
  profiles.scene.run.sets = 4;
  profiles.scene.run.set_time = 10.0;
  granflow::io::write_profiles(dir.file("p.h5"), profiles);
  const std::string out = dir.file("figures");
  ASSERT_EQ(run("plot history " + dir.file("p.h5") + " -o " + out), 0);
  EXPECT_TRUE(is_png(out + "/flow_history.png"));
  const auto all = data_block(out + "/flow_history.gp", "run0");
  ASSERT_EQ(all.size(), 201u);
  EXPECT_DOUBLE_EQ(all.front()[0], 0.0);
  const auto sets = data_block(out + "/flow_history.gp", "run0s");
  ASSERT_EQ(sets.size(), 81u);  // 50 … 90 after the tilt, both ends
  EXPECT_NEAR(sets.front()[0], 50.0, 1e-9);
  EXPECT_NEAR(sets.back()[0], 90.0, 1e-9);
  const auto steady = data_block(out + "/flow_history.gp", "run0t");
  ASSERT_EQ(steady.size(), 1u);
  EXPECT_NEAR(steady[0][0], 40.5, 1e-9);
  EXPECT_NEAR(steady[0][1], 1.0 - std::exp(-40.5 / 20.0), 1e-6);

  const granflow::testing::Result r = granflow::testing::run_granflow("plot history " + dir.file("none.h5") + " -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.output, "granflow: " + dir.file("none.h5") +
                          ": no flow history (/history; files of runs started before granflow kept it have none)\n");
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
