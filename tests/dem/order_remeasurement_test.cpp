// The order maps of a finished run measured again on snapshots (dem/order_remeasurement.hpp):
// each set is measured on the snapshots inside it, and nothing but the order maps changes; the cut-off of the frames' mean g(r) on small noisy hexagonal layers lies
// where the large-sample trough lies, while single frames scatter; frames are split into the
// profile's sets by their time; and a set without frames or a frame without a time is an error
// naming the input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "../cli/run_granflow.hpp"
#include "../io/test_files.hpp"
#include "granflow/dem/lammps_dump.hpp"
#include "granflow/dem/measurement_setup.hpp"
#include "granflow/dem/order_remeasurement.hpp"
#include "granflow/dem/q6.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/io/scene.hpp"
#include "lattices.hpp"

namespace granflow::dem {
namespace {

using ::testing::HasSubstr;

std::vector<std::string> files_in(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// Equal bin for bin, NaN where the other is NaN.
bool same_map(const io::SectionMap& a, const io::SectionMap& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && ((a.array() == b.array()) || (a.array().isNaN() && b.array().isNaN())).all();
}

// A native run's snapshots (every 0.1, its sample interval; the samples fall on whole multiples
// of the sample's steps, the snapshots on multiples after the tilt, so they are other frames of
// the same flow), re-measured with the run's cut-off: each set's maps are those of a
// CrossSectionAccumulator fed the frames whose time lies in that set, and every other field is
// the run's own.
TEST(OrderRemeasurement, EachSetIsMeasuredOnTheSnapshotsInsideItAndOnlyTheOrderMapsChange) {
  ::granflow::testing::ScratchFolder folder;
  const std::string scene = folder.file("scene.toml"), out = folder.file("run.h5");
  std::ofstream(scene) << "[channel]\nlength = 8.0\nwidth = 5.0\n[particles]\ncount = 160\n"
                          "[run]\nsettle_time = 0.5\nmax_steady_wait = 0.5\nsets = 2\nset_time = 0.5\n"
                          "sample_interval = 0.1\n[measure]\nq6_cutoff = 1.4\n";
  const auto run = ::granflow::testing::run_granflow("dem " + scene + " -o " + out + " --threads 1 --snapshots 0.1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const io::Profiles profiles = io::read_profiles(out);
  const std::vector<std::string> dumps = files_in(out + ".snapshots");

  const OrderRemeasurement r = remeasure_order(profiles, dumps, std::nullopt);
  EXPECT_EQ(r.frames_per_set, (std::vector<std::size_t>{5, 5}));
  EXPECT_EQ(r.frames_outside, dumps.size() - 10);
  EXPECT_EQ(r.profiles.measurement.at("q6_cutoff"), 1.4);
  EXPECT_EQ(r.profiles.measurement_notes.at("q6_cutoff_source"), "scene");

  // The same frames by hand: set k holds (t0 + k T, t0 + (k + 1) T].
  const double t0 = profiles.measurement.at("measurement_start"), T = 0.5;
  const BinGrid grid = measurement_grid(profiles.scene, (double(profiles.ny()) - 0.5) * 1.0);
  CoarseGrainOptions options = coarse_grain_options(profiles.scene, 1.4);
  options.fields = {"q6", "q6_local"};
  std::vector<CrossSectionAccumulator> sets(2, CrossSectionAccumulator(grid, options));
  for (const std::string& dump : dumps) {
    const LammpsDumpFrameIndex index = index_lammps_dump(dump).at(0);
    ASSERT_TRUE(index.time.has_value());
    for (int k = 0; k < 2; ++k)
      if (*index.time > t0 + k * T + 1e-6 && *index.time <= t0 + (k + 1) * T + 1e-6)
        sets[std::size_t(k)].add_sample(read_lammps_frame(profiles.scene, index, nullptr));
  }
  const io::Profiles expected = combine_sets(grid, {sets[0].finish(), sets[1].finish()});
  std::size_t compared = 0;
  for (const char* name : {"q6", "q6_local", "q6_excluded_fraction", "q6_psi2", "q6_in_layer_neighbours", "q6_3d"}) {
    const io::SectionMap& a = expected.mean.at(name);
    const io::SectionMap& b = r.profiles.field(name);
    ASSERT_EQ(a.rows(), b.rows());
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      ASSERT_EQ(std::isnan(a.data()[i]), std::isnan(b.data()[i])) << name << " bin " << i;
      if (std::isnan(a.data()[i])) continue;
      EXPECT_EQ(a.data()[i], b.data()[i]) << name << " bin " << i;
      ++compared;
    }
    EXPECT_FALSE(b.isApprox(profiles.field(name))) << name << ": other frames than the run's samples";
  }
  EXPECT_GT(compared, 50u);
  for (const auto& [name, map] : profiles.mean)
    if (name.rfind("q6", 0) != 0) {
      EXPECT_TRUE(same_map(r.profiles.field(name), map)) << name;
    }
  EXPECT_EQ(r.profiles.set_flow_rate, profiles.set_flow_rate);
}

// Synthetic frames in a LAMMPS dump with ITEM: TIME and no mass column, one layer each.
void write_frame(std::ofstream& out, const MeasurementFrame& f, double time, long step) {
  out << "ITEM: TIME\n" << time << "\nITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << f.size()
      << "\nITEM: BOX BOUNDS pp ff ff\n0 " << f.length << "\n0 10\n" << -0.5 * f.width << " " << 0.5 * f.width
      << "\nITEM: ATOMS id type x y z vx vy vz diameter\n";
  char row[160];
  for (std::size_t i = 0; i < f.size(); ++i) {
    std::snprintf(row, sizeof row, "%zu 1 %.9g %.9g %.9g 0 0 0 1\n", i + 1, f.position[i].x, f.position[i].y,
                  f.position[i].z);
    out << row;
  }
}

// A profile of `sets` sets of 10 time units from t = 100 over a 10 × 1 × W channel holding the
// layer (its maps are not read: remeasure_order only takes the scene, bins and window).
io::Profiles layer_profile(const MeasurementFrame& layer, int sets, const std::string& cutoff_line) {
  io::Profiles p;
  p.scene = io::parse_scene("[channel]\nlength = " + std::to_string(layer.length) + "\nwidth = " +
                            std::to_string(layer.width) + "\n[particles]\ncount = " + std::to_string(layer.size()) +
                            "\n[measure]\nbin_dz = " + std::to_string(layer.width) + "\n" + cutoff_line);
  p.y = Eigen::VectorXd::LinSpaced(3, 0.5, 2.5);
  p.z = Eigen::VectorXd::Zero(1);
  p.measurement = {{"measurement_start", 100.0}, {"set_time", 10.0}, {"sets", double(sets)}, {"q6_cutoff", 1.2}};
  return p;
}

// Twenty frames of a small noisy hexagonal layer (10 × 8 rows, 80 particles, σ = 0.08 d): one
// frame's trough is a few dozen pairs and its centre scatters; the mean g(r) of the twenty puts
// it where 1600-particle frames put it (1.375–1.381 d, docs/physics.md).
TEST(OrderRemeasurement, TheCutOffOfTheFramesMeanPairDistributionDoesNotScatterLikeOneFrame) {
  ::granflow::testing::ScratchFolder folder;
  std::mt19937_64 rng(7);
  const std::string dump = folder.file("frames.dump");
  double single_lo = 10.0, single_hi = 0.0;
  {
    std::ofstream out(dump);
    for (int f = 0; f < 20; ++f) {
      const MeasurementFrame layer = testing::noisy_hexagonal_layer(10.0, 8, 1.0, 0.08, rng);
      const double single = first_minimum(in_layer_pair_distribution(layer, 0.1, 2.5, 0.02));
      single_lo = std::min(single_lo, single);
      single_hi = std::max(single_hi, single);
      write_frame(out, layer, 100.5 + f, 1000 + f);
    }
  }
  std::mt19937_64 shape_rng(7);
  const io::Profiles profile = layer_profile(testing::noisy_hexagonal_layer(10.0, 8, 1.0, 0.08, shape_rng), 2, "");
  const OrderRemeasurement r = remeasure_order(profile, {dump}, std::nullopt);
  EXPECT_EQ(r.frames_per_set, (std::vector<std::size_t>{10, 10}));
  const double cutoff = r.profiles.measurement.at("q6_cutoff");
  EXPECT_NEAR(cutoff, 1.378, 0.012);
  EXPECT_GT(single_hi - single_lo, 2.0 * std::abs(cutoff - 1.378));
  EXPECT_THAT(r.profiles.measurement_notes.at("q6_cutoff_source"), HasSubstr("averaged over 20 snapshot frames"));
  EXPECT_EQ(r.run_cutoff, 1.2);
  EXPECT_EQ(r.profiles.measurement.at("q6_cutoff_of_the_run"), 1.2);
  // The layer's bin (bin 1, y in [1, 2)) is hexagonal, its q6 lowered by the noise alone: a bond's
  // angle scatters by δθ with variance ≈ 2σ²/d² (both ends move), and ⟨cos 6δθ⟩ = exp(−18 · 2σ²) = 0.794.
  EXPECT_NEAR(r.profiles.field("q6")(1, 0), std::exp(-36.0 * 0.08 * 0.08), 0.03);
  EXPECT_LT(r.profiles.field("q6_psi2")(1, 0), 0.1);
}

TEST(OrderRemeasurement, ASetWithoutFramesAndAFrameWithoutATimeAreErrorsNamingTheInput) {
  ::granflow::testing::ScratchFolder folder;
  const MeasurementFrame layer = testing::hexagonal_layer(10.0, 4, 1.0, 0.0, 0.0);
  const io::Profiles profile = layer_profile(layer, 2, "q6_cutoff = 1.4\n");
  const std::string only_first_set = folder.file("first.dump");
  {
    std::ofstream out(only_first_set);
    write_frame(out, layer, 105.0, 1);
  }
  try {
    remeasure_order(profile, {only_first_set}, std::nullopt);
    FAIL() << "no frame in set 2";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no snapshot frame in set 2"));
  }
  const std::string untimed = folder.file("untimed.dump");
  {
    std::ofstream out(untimed);
    out << "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp ff ff\n0 10\n0 10\n-2 2\n"
           "ITEM: ATOMS id type x y z vx vy vz diameter\n1 1 1 1 0 0 0 0 1\n";
  }
  try {
    remeasure_order(profile, {untimed}, std::nullopt);
    FAIL() << "a frame without a time";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(untimed + ":1: the frame has no ITEM: TIME"));
  }
  // With a clock, the step gives the time: t = 100 + (15 − 5) · 0.5 = 105 lies in set 1.
  const StepClock clock{100.0, 5, 0.5};
  EXPECT_DOUBLE_EQ(clock.time_of(15), 105.0);
}

// The command: one line naming the input and exit 1 for an output that is an input.
TEST(OrderRemeasurement, CommandRefusesToOverwriteAnInput) {
  ::granflow::testing::ScratchFolder folder;
  const std::string dump = folder.file("frames.dump");
  std::ofstream(dump) << "x\n";
  const auto r = ::granflow::testing::run_granflow("remeasure " + dump + " " + dump + " -o " + dump);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr(dump));
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

}  // namespace
}  // namespace granflow::dem
