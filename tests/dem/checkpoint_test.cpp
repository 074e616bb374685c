// Restart equivalence and determinism.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>

#include "../io/test_files.hpp"
#include "granflow/dem/checkpoint.hpp"
#include "granflow/dem/settling.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/hdf5_file.hpp"

namespace granflow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

io::Scene scene() {
  io::Scene s;
  s.channel.length = 8.0;
  s.channel.width = 5.0;
  s.channel.wall_friction = 0.3;  // frictional walls: their histories are part of the state
  s.particles.count = 250;
  s.run.seed = 9;
  return s;
}

// A flowing state: settled briefly, tilted, flowed.
Simulation flowing(int threads) {
  Simulation sim = Simulation::channel(scene(), threads);
  SettleOptions quick;
  quick.max_time = 4.0;
  settle_untilted(sim, quick);
  sim.set_gravity(gravity_at_inclination(28.0 * kPi / 180.0));
  sim.step(1500);
  return sim;
}

void expect_identical(const Simulation& a, const Simulation& b) {
  const auto &p = a.particles(), &q = b.particles();
  EXPECT_EQ(a.step_count(), b.step_count());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(p.id, q.id);
  EXPECT_EQ(p.x, q.x);
  EXPECT_EQ(p.y, q.y);
  EXPECT_EQ(p.z, q.z);
  EXPECT_EQ(p.vx, q.vx);
  EXPECT_EQ(p.vy, q.vy);
  EXPECT_EQ(p.wz, q.wz);
  EXPECT_EQ(p.wall_lo_shear, q.wall_lo_shear);
  ASSERT_EQ(a.neighbours().pairs.size(), b.neighbours().pairs.size());
  for (std::size_t k = 0; k < a.neighbours().pairs.size(); ++k)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(a.neighbours().pairs[k].shear[c], b.neighbours().pairs[k].shear[c]);
}

TEST(Checkpoint, RestartContinuesBitIdenticallyWithOneThread) {
  testing::ScratchFolder folder;
  Simulation uninterrupted = flowing(1);
  const std::string path = folder.file("state.h5");
  io::Scene s = scene();
  write_checkpoint(path, uninterrupted, {&s, nullptr, {{"stage", "flowing"}}, {}});
  uninterrupted.step(1500);  // spans several rebuilds

  LoadedCheckpoint loaded = read_checkpoint(path, 1);
  ASSERT_TRUE(loaded.scene.has_value());
  EXPECT_EQ(loaded.scene->particles.count, 250);
  EXPECT_EQ(loaded.labels.at("stage"), "flowing");
  EXPECT_EQ(loaded.simulation.rng_state(), uninterrupted.rng_state());
  loaded.simulation.step(1500);
  expect_identical(uninterrupted, loaded.simulation);
}

TEST(Checkpoint, RejectsAFileThatIsNotACheckpoint) {
  testing::ScratchFolder folder;
  const std::string path = folder.file("other.h5");
  { io::Hdf5Writer w(path, "granflow-profiles", 1); w.close(); }
  EXPECT_THROW(read_checkpoint(path), Error);
  EXPECT_THROW(read_checkpoint(folder.file("missing.h5")), Error);
}

TEST(Determinism, SameSeedSameThreadsSameResult) {
  // One thread from the scene on.
  expect_identical(flowing(1), flowing(1));
  // Two and three threads over 1500 flowing steps (with rebuilds) from the same state; three
  // threads share this bed's few layers of cells (a thread of one layer waits for the next).
  const Simulation start = flowing(1);
  for (int threads : {2, 3}) {
    Simulation a = start, b = start;
    a.set_threads(threads);
    b.set_threads(threads);
    a.step(1500);
    b.step(1500);
    EXPECT_GT(a.neighbours().builds, start.neighbours().builds);
    expect_identical(a, b);
  }
}

TEST(Determinism, ThreadsAgreeWithOneThreadToRoundOff) {
  // Different thread counts sum the forces on the particles two threads share in a different
  // order: equal to round-off at first, diverging only through the chaos of the flow; 200 steps
  // after the same state keep every particle within 1e-9.
  const Simulation start = flowing(1);
  for (int threads : {2, 3}) {
    Simulation one = start, many = start;
    many.set_threads(threads);
    one.step(200);
    many.step(200);
    const auto &p = one.particles(), &q = many.particles();
    ASSERT_EQ(p.id, q.id);  // the same list: a new thread count only splits its work anew
    double worst = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, std::fabs(p.vx[i] - q.vx[i]));
    EXPECT_LT(worst, 1e-9);
    EXPECT_NEAR(many.flow_rate(), one.flow_rate(), 1e-9 * std::fabs(one.flow_rate()));
  }
}

TEST(Determinism, CheckpointWithoutCellLayersIsRebuiltAndRuns) {
  // A checkpoint of the earlier format has per-thread ranges and no cell layers: its list is
  // rebuilt at the first step (contact histories carried by id), and the run continues as the
  // uninterrupted one does, to round-off (the new list orders the pairs differently).
  testing::ScratchFolder folder;
  const std::string path = folder.file("old.h5");
  Simulation sim = flowing(1);
  write_checkpoint(path, sim);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "/neighbours/layer_begin", H5P_DEFAULT), 0);
  ASSERT_GE(H5Fclose(file), 0);
  Simulation resumed = read_checkpoint(path, 2).simulation;
  const std::int64_t builds = resumed.neighbours().builds;
  resumed.step(10);
  sim.step(10);
  EXPECT_EQ(resumed.neighbours().builds, builds + 1);
  EXPECT_NEAR(resumed.flow_rate(), sim.flow_rate(), 1e-9 * std::fabs(sim.flow_rate()));
}

TEST(Determinism, CheckpointWithLayersThatMissThePairsIsRefused) {
  // Layers that do not hold each pair within its owner's layer and the next would let two
  // threads write to one particle at once: the reader refuses them, naming the file.
  testing::ScratchFolder folder;
  const std::string path = folder.file("layers.h5");
  const Simulation sim = flowing(1);
  write_checkpoint(path, sim);
  const std::size_t layers = sim.neighbours().layer_begin.size();
  ASSERT_GE(layers, 4u);
  // One particle in each layer but the last: their partners then lie layers above.
  std::vector<long long> squeezed(layers);
  for (std::size_t l = 0; l < layers; ++l) squeezed[l] = static_cast<long long>(l);
  squeezed.back() = static_cast<long long>(sim.particles().size());
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t set = H5Dopen2(file, "/neighbours/layer_begin", H5P_DEFAULT);
  ASSERT_GE(set, 0);
  ASSERT_GE(H5Dwrite(set, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, squeezed.data()), 0);
  H5Dclose(set);
  H5Fclose(file);
  try {
    read_checkpoint(path);
    FAIL() << "inconsistent layers were read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cell layers"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace granflow::dem
