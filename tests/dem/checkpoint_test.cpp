// Restart equivalence and determinism.
#include <gtest/gtest.h>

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
  // Two threads over 1500 flowing steps (several rebuilds) from the same state.
  const Simulation start = flowing(1);
  Simulation a = start, b = start;
  a.set_threads(2);
  b.set_threads(2);
  a.step(1500);
  b.step(1500);
  expect_identical(a, b);
}

TEST(Determinism, ThreadsAgreeWithOneThreadToRoundOff) {
  // Different thread counts sum forces in a different order: equal to round-off at first,
  // diverging only through the chaos of the flow; 200 steps after the same state keep every
  // particle within 1e-9. (This caught per-thread force buffers that missed partners across
  // the periodic boundary.)
  Simulation one = flowing(1);
  Simulation two = one;
  two.set_threads(2);
  one.step(200);
  two.step(200);
  // The thread count changes the work ranges, so `two` rebuilt (and re-sorted) its list: match
  // particles by id.
  const auto &p = one.particles(), &q = two.particles();
  std::vector<std::size_t> index_in_two(q.size());
  for (std::size_t j = 0; j < q.size(); ++j) index_in_two[static_cast<std::size_t>(q.id[j])] = j;
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, std::fabs(p.vx[i] - q.vx[index_in_two[static_cast<std::size_t>(p.id[i])]]));
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(two.flow_rate(), one.flow_rate(), 1e-9 * std::fabs(one.flow_rate()));
}

}  // namespace
}  // namespace granflow::dem
