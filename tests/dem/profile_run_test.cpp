// The profile run end to end on small channels: the paper's momentum-balance checks on the
// measured stress, and exact resumption from a checkpoint.
#include "granflow/dem/profile_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "../io/test_files.hpp"
#include "granflow/dem/settling.hpp"
#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

io::Scene small_scene(double beta_deg, long count, double set_time, long sets) {
  return io::parse_scene("[channel]\nlength = 6\nwidth = 6\nwall_friction = 0.0\ninclination_deg = " +
                         std::to_string(beta_deg) + "\n[particles]\ncount = " + std::to_string(count) +
                         "\n[run]\nsettle_time = 5\nmax_steady_wait = 20\nsets = " + std::to_string(sets) +
                         "\nset_time = " + std::to_string(set_time) + "\nsample_interval = 0.1\n",
                         "small.toml");
}

// Two runs that must agree bit for bit (one thread): every mean map (NaN where both are NaN),
// the flow history observation for observation, and the sets' flow rates.
void expect_identical_runs(const io::Profiles& expected, const io::Profiles& actual) {
  ASSERT_EQ(actual.mean.size(), expected.mean.size());
  for (const auto& [name, map] : expected.mean) {
    const io::SectionMap& other = actual.mean.at(name);
    for (Eigen::Index i = 0; i < map.size(); ++i) {
      const double a = map.data()[i], b = other.data()[i];
      EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << name << " " << a << " " << b;
    }
  }
  ASSERT_EQ(actual.history.size(), expected.history.size());
  for (const auto& [name, series] : expected.history) EXPECT_TRUE(actual.history.at(name) == series) << name;
  EXPECT_TRUE(actual.set_flow_rate == expected.set_flow_rate);
}

// A process that dies: the run throws RunCrash at the first progress report (one per chunk) for
// which `dies` holds, leaving the checkpoint it last wrote (every checkpoint_every).
struct RunCrash {};
void crash_when(ProfileRunOptions& options, double checkpoint_every, std::function<bool(const Progress&)> dies) {
  options.checkpoint_every = checkpoint_every;
  options.progress_interval = 0.0;
  options.progress = [dies = std::move(dies)](const Progress& g) {
    if (dies(g)) throw RunCrash{};
  };
}

// ∫_y^top φ dy′ on the bin centres' grid (midpoint rule over the bins above y).
double load_above(const io::Profiles& p, std::size_t i, std::size_t k) {
  const double dy = p.scene.measure.bin_dy;
  double sum = 0.5 * p.field("phi")(i, k) * dy;
  for (std::size_t j = i + 1; j < p.ny(); ++j) sum += p.field("phi")(j, k) * dy;
  return sum;
}

// Width averages of a map row (over all z bins).
double row_mean(const io::SectionMap& m, std::size_t i) { return m.row(Eigen::Index(i)).mean(); }

// The width-averaged ∫_y^H φ dy′ above bin row i.
double width_averaged_load_above(const io::Profiles& p, std::size_t i) {
  double load = 0.0;
  for (std::size_t k = 0; k < p.nz(); ++k) load += load_above(p, i, k) / double(p.nz());
  return load;
}

// The index of the top row inside the material (width-averaged φ above 0.3).
std::size_t top_row(const io::Profiles& p) {
  std::size_t top = 0;
  while (top + 1 < p.ny() && row_mean(p.field("phi"), top + 1) > 0.3) ++top;
  return top;
}

TEST(ProfileRun, StaticBedCarriesItsWeight) {
  // β = 0, frictionless walls: the width-averaged −σyy(y) = ρp g ∫_y^H φ dy′ (3 % in the bulk, the
  // required accuracy). Single 1-d columns need not carry their own weight (arching between columns),
  // only the whole width must, since frictionless walls carry none.
  io::Scene scene = small_scene(0.0, 400, 2.0, 2);
  scene.run.steady_window = 5.0;
  io::Profiles p = run_profiles(scene, ProfileRunOptions{});
  EXPECT_EQ(p.steady_state, io::SteadyState::reached);
  const std::size_t top = top_row(p);
  ASSERT_GT(top, 6u);
  for (std::size_t i = 1; i + 2 < top; ++i) {
    double weight = io::kParticleDensity * width_averaged_load_above(p, i);
    EXPECT_NEAR(-row_mean(p.field("stress_yy"), i), weight, 0.03 * weight) << "y = " << p.y[Eigen::Index(i)];
  }
}

TEST(ProfileRun, TiltedBedCarriesItsDownslopeWeightOnBaseAndWalls) {
  // A bed at rest below its angle of repose between frictional walls (μpw = 0.5): the downslope
  // momentum balance of the layer above the plane through row i is exact at rest,
  //   ρp g sin β ∫∫_{y > y_i} φ dA = ∫ σxy(y_i) dz + Σ_walls ∫_{y_i}^H τw dy,
  // with τw the walls' tractions measured from the wall contacts themselves (row i's own wall
  // traction counted half). The walls carry more than 10 % here, so without them the balance
  // fails. Single rows scatter by ±6 % (σxy of the frozen force network of 400 particles, rows of
  // ~60 contacts; more samples of a bed at rest do not average it), so the balance is asserted
  // summed over the rows, to 3 % as for the static weight above; the walls' friction is mobilised
  // at most to μpw: |τw| ≤ μpw σw in every bin.
  io::Scene scene = small_scene(14.0, 400, 2.0, 2);
  scene.channel.wall_friction = 0.5;
  scene.run.steady_window = 5.0;
  io::Profiles p = run_profiles(scene, ProfileRunOptions{});
  ASSERT_EQ(p.steady_state, io::SteadyState::reached);
  const io::SectionMap& tau_w = p.wall_mean.at("shear_stress");
  const io::SectionMap& sigma_w = p.wall_mean.at("normal_stress");
  const std::size_t top = top_row(p);
  ASSERT_GT(top, 6u);
  const double sin_beta = std::sin(io::inclination_rad(scene.channel)), dy = scene.measure.bin_dy;
  const double width = scene.channel.width;
  double drive_sum = 0.0, carried_sum = 0.0;
  for (std::size_t i = 1; i + 2 < top; ++i) {
    const double drive = io::kParticleDensity * sin_beta * width_averaged_load_above(p, i) * width;
    double walls = 0.5 * (tau_w(Eigen::Index(i), 0) + tau_w(Eigen::Index(i), 1)) * dy;
    for (std::size_t j = i + 1; j < p.ny(); ++j) walls += (tau_w(Eigen::Index(j), 0) + tau_w(Eigen::Index(j), 1)) * dy;
    EXPECT_GT(walls, 0.1 * drive) << "y = " << p.y[Eigen::Index(i)];
    drive_sum += drive;
    carried_sum += row_mean(p.field("stress_xy"), i) * width + walls;
  }
  EXPECT_NEAR(carried_sum, drive_sum, 0.03 * drive_sum);
  for (Eigen::Index i = 0; i < tau_w.rows(); ++i)
    for (Eigen::Index side = 0; side < 2; ++side)
      EXPECT_LE(std::abs(tau_w(i, side)), 0.5 * sigma_w(i, side) * (1.0 + 1e-9)) << "row " << i << " side " << side;
}

TEST(ProfileRun, FlowingLayerBalancesGravityWithShearStress) {
  // Frictionless walls: the x momentum balance ∂σxy/∂y + ρp φ g sin β = 0 with σxy(H) = 0 gives
  // σxy(y) = ρp g sin β ∫_y^H φ dy′ in the bulk of a steady flow, σ tension-positive (the paper's
  // momentum-balance check, to 10 %; docs/physics.md "Fields" states the sign convention: with
  // tension-positive σ (checked by −σyy = weight above) the sign is +.
  io::Scene scene = small_scene(22.0, 400, 5.0, 2);
  scene.run.settle_time = 20.0;
  scene.run.max_steady_wait = 40.0;
  ProfileRunOptions options;
  scene.run.steady_window = 10.0;
  io::Profiles p = run_profiles(scene, options);
  const std::size_t top = top_row(p);
  const double sin_beta = std::sin(io::inclination_rad(scene.channel));
  for (std::size_t i = 1; i + 2 < top; ++i) {
    double drive = io::kParticleDensity * sin_beta * width_averaged_load_above(p, i);
    EXPECT_NEAR(row_mean(p.field("stress_xy"), i), drive, 0.1 * drive) << "y = " << p.y[Eigen::Index(i)];
    EXPECT_EQ(p.field("shear_stress")(Eigen::Index(i), 0), p.field("stress_xy")(Eigen::Index(i), 0));
  }
  // Mirror symmetry of the depth-averaged vx(z) across the width: two sets of 5 time units of a
  // 400-particle layer leave a few per cent of noise on a column's depth average; 10 % is ~3σ.
  const io::SectionMap& vx = p.field("vx");
  Eigen::VectorXd column = vx.topRows(Eigen::Index(top)).colwise().mean().transpose();
  for (Eigen::Index k = 0; k < column.size() / 2; ++k)
    EXPECT_NEAR(column[k], column[column.size() - 1 - k], 0.1 * column.mean()) << "z = " << p.z[k];
}

TEST(ProfileRun, AResumedRunEqualsTheUninterruptedOne) {
  granflow::testing::ScratchFolder dir;
  io::Scene scene = small_scene(22.0, 150, 1.0, 2);
  scene.run.settle_time = 1.0;
  scene.run.max_steady_wait = 2.0;
  ProfileRunOptions options;
  scene.run.steady_window = 1.0;
  io::Profiles whole = run_profiles(scene, options);

  options.checkpoint_path = dir.file("run.ckpt.h5");
  // The process dies inside the second set.
  crash_when(options, 0.3, [](const Progress& g) { return g.stage == "measuring set 2"; });
  EXPECT_THROW(run_profiles(scene, options), RunCrash);
  options.progress = {};
  options.resume = true;
  io::Profiles resumed = run_profiles(scene, options);
  // The flow history survives the crash too: the same series, observation for observation.
  ASSERT_EQ(resumed.history.size(), 3u);
  expect_identical_runs(whole, resumed);
}

// A checkpointed two-set run of the small channel that never passes the steady-state test (every
// wait runs out): settle_time 1, steady_window 1, sets of 1.
struct NeverSteadyRun {
  io::Scene scene;
  ProfileRunOptions options;
};
NeverSteadyRun never_steady_run(const granflow::testing::ScratchFolder& dir, double max_steady_wait) {
  NeverSteadyRun r{small_scene(22.0, 150, 1.0, 2), {}};
  r.scene.run.settle_time = 1.0;
  r.scene.run.max_steady_wait = max_steady_wait;
  r.scene.run.steady_window = 1.0;
  r.options.steady.max_relative_drift = -1.0;
  r.options.checkpoint_path = dir.file("run.ckpt.h5");
  return r;
}

// A run that measured a transient (its wait ran out), resumed with a scene that waits longer, goes
// back to the transient from its last state: the measurement starts later, on the continued
// flow, and the history runs on without a gap; with the same wait it only rewrites its profiles.
TEST(ProfileRun, AResumedTransientWithALongerWaitWaitsAgainBeforeMeasuring) {
  granflow::testing::ScratchFolder dir;
  auto [scene, options] = never_steady_run(dir, 1.0);
  const io::Profiles first = run_profiles(scene, options);
  ASSERT_EQ(first.steady_state, io::SteadyState::not_reached);
  const double tilt = first.measurement.at("tilt_time");
  const double first_start = first.measurement.at("measurement_start");
  EXPECT_NEAR(first_start - tilt, 2.0, 1e-3);  // settle_time + max_steady_wait

  options.resume = true;
  const io::Profiles same = run_profiles(scene, options);
  EXPECT_EQ(same.measurement.at("measurement_start"), first_start);
  EXPECT_TRUE(same.set_flow_rate == first.set_flow_rate);

  scene.run.max_steady_wait = 4.0;
  const io::Profiles longer = run_profiles(scene, options);
  // The first run ended at tilt + 2 + 2 sets; waiting resumes there until tilt + 1 + 4, in whole
  // windows of 1, so the new sets start at tilt + 5 and end at tilt + 7.
  EXPECT_NEAR(longer.measurement.at("measurement_start") - tilt, 5.0, 1e-3);
  EXPECT_EQ(longer.measurement.at("tilt_time"), tilt);
  EXPECT_EQ(longer.steady_state, io::SteadyState::not_reached);
  const Eigen::VectorXd& time = longer.history.at("time");
  EXPECT_NEAR(time[0], first.history.at("time")[0], 1e-12);
  EXPECT_NEAR(time[time.size() - 1] - tilt, 7.0, 0.2);
  for (Eigen::Index k = 1; k < time.size(); ++k) ASSERT_LE(time[k] - time[k - 1], 0.5 + 1e-9) << "gap at " << time[k];
  EXPECT_FALSE(longer.set_flow_rate == first.set_flow_rate);

  // Going back to waiting drops the sets, so their number and length may change with the wait.
  // From tilt + 7 it waits until tilt + 1 + 8, then measures one set of 0.5.
  scene.run.max_steady_wait = 8.0;
  scene.run.sets = 1;
  scene.run.set_time = 0.5;
  const io::Profiles fewer = run_profiles(scene, options);
  EXPECT_EQ(fewer.set_flow_rate.size(), 1);
  EXPECT_NEAR(fewer.measurement.at("measurement_start") - tilt, 9.0, 1e-3);
}

// The resume rule belongs to the run, not to the command line: once the sets have started only the
// wait may change and the sets grow; another law, another set length or fewer sets than done is
// refused with the message naming what may change; a missing checkpoint is named.
TEST(ProfileRun, AResumedRunRefusesAnotherScene) {
  granflow::testing::ScratchFolder dir;
  auto [scene, options] = never_steady_run(dir, 1.0);
  options.resume = true;
  try {
    run_profiles(scene, options);
    FAIL() << "resumed without a checkpoint";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), options.checkpoint_path + ": no checkpoint to resume from");
  }
  options.resume = false;
  run_profiles(scene, options);  // finished: stage "measuring", all sets done
  options.resume = true;
  const std::string only_wait =
      " (once the sets have started only run.max_steady_wait may change, and run.sets grow from the 2 done)";
  for (auto change : {+[](io::Scene& s) { s.channel.wall_friction = 0.1; }, +[](io::Scene& s) { s.run.sets = 1; },
                      +[](io::Scene& s) { s.run.set_time = 2.0; }}) {
    io::Scene other = scene;
    change(other);
    try {
      run_profiles(other, options);
      FAIL() << "resumed with another scene";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), options.checkpoint_path + ": the checkpoint is of a different scene" + only_wait);
    }
  }
}

// A finished run resumed with more sets continues its measurement: its profiles, set flow rates and
// history are those of the run made with that many sets from the start (one thread: bit for bit).
TEST(ProfileRun, AFinishedRunResumedWithMoreSetsEqualsTheLongerRun) {
  granflow::testing::ScratchFolder dir;
  auto [scene, options] = never_steady_run(dir, 1.0);
  run_profiles(scene, options);  // two sets
  scene.run.sets = 3;
  options.resume = true;
  const io::Profiles extended = run_profiles(scene, options);

  granflow::testing::ScratchFolder other;
  ProfileRunOptions straight = options;
  straight.resume = false;
  straight.checkpoint_path = other.file("run.ckpt.h5");
  const io::Profiles longer = run_profiles(scene, straight);
  ASSERT_EQ(extended.set_flow_rate.size(), 3);
  EXPECT_EQ(extended.measurement.at("measurement_start"), longer.measurement.at("measurement_start"));
  expect_identical_runs(longer, extended);
}

// A checkpoint inside a set holds that set's first samples (and the history has them): resumed
// with no more sets than those done, the run would drop them, so it is refused.
TEST(ProfileRun, ACheckpointInsideASetRefusesFewerSetsThanIt) {
  granflow::testing::ScratchFolder dir;
  auto [scene, options] = never_steady_run(dir, 1.0);
  double second_set = INFINITY;
  crash_when(options, 0.25, [&](const Progress& g) {
    if (g.stage == "measuring set 2" && std::isinf(second_set)) second_set = g.time;
    return g.stage == "measuring set 2" && g.time > second_set + 0.6;
  });
  EXPECT_THROW(run_profiles(scene, options), RunCrash);
  options.progress = {};
  options.resume = true;
  scene.run.sets = 1;
  try {
    run_profiles(scene, options);
    FAIL() << "dropped the samples of the second set";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              options.checkpoint_path + ": the checkpoint is inside set 2; resume with run.sets of at least 2");
  }
}

// A run's checkpoint is named after its profiles file, and a checkpoint's name leads back to it
// (granflow status names runs by it, plot history tells checkpoints from profiles files by it).
TEST(ProfileRun, ACheckpointIsNamedAfterItsProfilesFile) {
  EXPECT_EQ(checkpoint_path_for("runs/a.h5"), "runs/a.h5.checkpoint.h5");
  EXPECT_EQ(profiles_path_of_checkpoint(checkpoint_path_for("runs/a.h5")), "runs/a.h5");
  EXPECT_EQ(profiles_path_of_checkpoint("runs/a.h5"), "");
  EXPECT_EQ(profiles_path_of_checkpoint(".checkpoint.h5"), "");
}

// read_run_status reports a checkpoint as the run left it: stage, sets done, the times, the wait
// left in the transient, and the steady-state test's drifts on the last window of the history —
// the same numbers the detector computes from that history.
TEST(ProfileRun, RunStatusReadsTheStageTimesAndDriftsOfACheckpoint) {
  granflow::testing::ScratchFolder dir;
  auto [scene, options] = never_steady_run(dir, 3.0);
  double stop = 1e9;
  crash_when(options, 0.5, [&](const Progress& g) { return g.stage == "transient" && g.time > stop; });
  const io::Profiles whole = run_profiles(scene, options);  // also writes the final checkpoint
  const double tilt = whole.measurement.at("tilt_time");

  RunStatus done = read_run_status(options.checkpoint_path);
  EXPECT_EQ(done.stage, RunStage::measuring);
  EXPECT_EQ(done.sets_done, 2u);
  EXPECT_EQ(done.tilt_time, tilt);
  EXPECT_TRUE(std::isnan(done.steady_time));
  EXPECT_TRUE(std::isnan(done.wait_left));
  const Eigen::VectorXd& t = whole.history.at("time");
  const Eigen::VectorXd& v = whole.history.at("flow_velocity");
  EXPECT_GE(done.time, t[t.size() - 1]);  // the last sample is at most one sample interval before the end
  EXPECT_LT(done.time, t[t.size() - 1] + scene.run.sample_interval + 1e-9);
  EXPECT_EQ(done.flow_velocity, v[v.size() - 1]);
  SteadyStateCriterion criterion;
  criterion.window = scene.run.steady_window;
  SteadyStateDetector detector(criterion);
  for (Eigen::Index k = 0; k < t.size(); ++k)
    detector.add({t[k], whole.history.at("kinetic_energy")[k], v[k]});
  EXPECT_EQ(done.flow_velocity_drift, detector.flow_velocity_drift());
  EXPECT_EQ(done.kinetic_energy_drift, detector.kinetic_energy_drift());
  EXPECT_TRUE(std::isfinite(done.flow_velocity_window_ago));
  // The sets' start and the whole history, as the profiles file has them.
  EXPECT_NEAR(done.measurement_start, whole.measurement.at("measurement_start"), 1e-9);
  EXPECT_TRUE(Eigen::Map<const Eigen::VectorXd>(done.history.time.data(), Eigen::Index(done.history.time.size())) == t);

  // A run stopped in its transient: the wait left counts from tilt + settle_time.
  stop = tilt + 2.0;
  std::filesystem::remove(options.checkpoint_path);
  EXPECT_THROW(run_profiles(scene, options), RunCrash);
  RunStatus waiting = read_run_status(options.checkpoint_path);
  EXPECT_EQ(waiting.stage, RunStage::transient);
  EXPECT_EQ(waiting.sets_done, 0u);
  EXPECT_NEAR(waiting.wait_left, tilt + 1.0 + 3.0 - waiting.time, 1e-9);
  EXPECT_GT(waiting.wait_left, 1.0);
  EXPECT_TRUE(std::isnan(waiting.measurement_start));
}

// A run given the settled state (ProfileRunOptions::settled) continues exactly as the run that
// settles its own channel: the same profiles and history, bit for bit with one thread; the scene,
// not the state, gives the law (another μpw changes the flow).
TEST(ProfileRun, ARunFromTheSettledChannelEqualsTheRunThatSettlesIt) {
  io::Scene scene = small_scene(22.0, 150, 1.0, 2);
  scene.channel.wall_friction = 0.1;
  scene.run.settle_time = 1.0;
  scene.run.max_steady_wait = 0.0;
  ProfileRunOptions options;
  const io::Profiles whole = run_profiles(scene, options);
  Simulation bed = Simulation::channel(scene, 1);
  settle_untilted(bed, SettleOptions{});
  options.settled = &bed;
  const io::Profiles from_bed = run_profiles(scene, options);
  expect_identical_runs(whole, from_bed);
  EXPECT_EQ(from_bed.measurement.at("tilt_time"), whole.measurement.at("tilt_time"));

  io::Scene rough = scene;
  rough.channel.wall_friction = 0.5;
  const io::SectionMap vx_rough = run_profiles(rough, options).mean.at("vx"), &vx = whole.mean.at("vx");
  double change = 0.0;
  for (Eigen::Index i = 0; i < vx.size(); ++i)
    if (std::isfinite(vx.data()[i]) && std::isfinite(vx_rough.data()[i])) change = std::max(change, std::abs(vx_rough.data()[i] - vx.data()[i]));
  EXPECT_GT(change, 0.0);
  scene.particles.count = 149;
  EXPECT_THROW(run_profiles(scene, options), Error);
}

TEST(ProfileRun, SetFlowRatesAgreeWithTheMassAveragedVelocityOfTheSamePhases) {
  // Volume-split weights make φ vx ΔyΔz Lx summed over the bins equal Σ_i V_i vx_i over the parts of
  // the spheres inside the bins, in every sample, and a set's φ vx is the sample mean of that (vx
  // is a mass-weighted ratio of sums). The history's mass-averaged velocity times the particles'
  // volume per length gives the same Σ over whole spheres: the two differ only by the slivers of
  // the lowest particles that dip into the base (y < 0), where they move slowly. Measured
  // 0.09–0.13 % over the sets; 0.3 % bounds a sliver of 1.5 % of the particle volume (a third of the
  // lowest layer of this 4-layer bed) moving at 20 % of the mean velocity.
  io::Scene scene = small_scene(24.0, 200, 1.0, 3);
  scene.run.settle_time = 2.0;
  scene.run.max_steady_wait = 0.0;
  io::Profiles p = run_profiles(scene, ProfileRunOptions{});
  ASSERT_EQ(p.set_flow_rate.size(), 3);
  const ParticleState initial = Simulation::channel(scene, 1).particles();
  double volume = 0.0;
  for (std::size_t i = 0; i < initial.size(); ++i) volume += 4.0 / 3.0 * M_PI * std::pow(initial.radius[i], 3);
  const double volume_per_length = volume / scene.channel.length;
  const Eigen::VectorXd& t = p.history.at("time");
  const Eigen::VectorXd& v = p.history.at("flow_velocity");
  const double start = p.measurement.at("measurement_start"), set_time = p.measurement.at("set_time");
  for (Eigen::Index k = 0; k < 3; ++k) {
    double sum = 0.0;
    int n = 0;
    for (Eigen::Index j = 0; j < t.size(); ++j)
      if (t[j] > start + double(k) * set_time + 1e-6 && t[j] < start + double(k + 1) * set_time + 1e-6) sum += v[j], ++n;
    ASSERT_EQ(n, 10) << "set " << k;  // set_time / sample_interval samples
    EXPECT_NEAR(p.set_flow_rate[k], sum / n * volume_per_length, 3e-3 * std::abs(p.set_flow_rate[k])) << "set " << k;
  }
  EXPECT_TRUE(p.measurement_notes.count("set_trend"));
}

}  // namespace
}  // namespace granflow::dem
