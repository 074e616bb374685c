// The LAMMPS engine end to end (skipped when LAMMPS is not installed): the deck dumps a known
// configuration that coarse-grains to the native engine's own fields for the same particles to
// round-off, the staged `granflow dem --engine lammps` run writes profiles, and without LAMMPS the
// command says `make deps-lammps` (exit 2); a run from a given settled state skips settling.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "../cli/run_granflow.hpp"
#include "../io/test_files.hpp"
#include "granflow/dem/coarse_grain.hpp"
#include "granflow/dem/contacts.hpp"
#include "granflow/dem/lammps_deck.hpp"
#include "granflow/dem/lammps_dump.hpp"
#include "granflow/dem/settling.hpp"
#include "granflow/dem/simulation_frame.hpp"
#include "granflow/io/profiles_file.hpp"
#include "lammps_installed.hpp"

namespace granflow::dem {
namespace {

using ::testing::HasSubstr;

// d = 1 particles (so every pair has the nominal m_eff = 1/2 and every wall contact m_eff = 1,
// where the LAMMPS rates reproduce the native dashpots exactly) in four overlapping layers on the
// scene's bumpy base: rows of 7 along the periodic x (spacing 6/7), 6 across z (spacing 0.98, the
// first row pressed 0.01 into the wall z = −3), layers 0.97 apart from y = 0.65 (the bottom one pressed into the base), small jitter. The bottom layer
// rests on the base with zero velocity (no dashpot against the base: granflow treats base spheres as
// infinitely massive, LAMMPS as spheres of mass (1 + √2) m — equal dashpots only at m_i = m, which
// holds here, but resting particles keep the test independent of that); the others move and spin.
Simulation known_configuration(const io::Scene& scene) {
  std::mt19937_64 rng(7);
  const BumpyBase base = make_bumpy_base(scene.channel.length, scene.channel.width, scene.channel.base_thickness, 1.0, rng);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004), speed(-0.3, 0.3);
  ParticleState s;
  std::int64_t id = 0;
  for (int layer = 0; layer < 4; ++layer)
    for (int k = 0; k < 6; ++k)
      for (int i = 0; i < 7; ++i) {
        s.add(id++, (i + 0.5) * 6.0 / 7.0 + jitter(rng), 0.65 + 0.97 * layer + jitter(rng), -2.51 + 0.98 * k + jitter(rng),
              1.0, io::kParticleDensity);
        if (layer == 0) continue;
        s.vx.back() = speed(rng), s.vy.back() = speed(rng), s.vz.back() = speed(rng);
        s.wx.back() = speed(rng), s.wy.back() = speed(rng), s.wz.back() = speed(rng);
      }
  const Model model = model_from_scene(scene);
  NeighbourList list;
  list.build(s, base, model.length, model.width, model.skin, 1);
  std::ostringstream rng_state;
  rng_state << rng;
  return Simulation(model, std::move(s), base, std::move(list), 0.0, 0, rng_state.str(), 1);
}

TEST(LammpsEngine, DumpOfAKnownConfigurationCoarseGrainsToTheNativeFieldsToRoundOff) {
  GRANFLOW_SKIP_WITHOUT_LAMMPS();
  ::granflow::testing::ScratchFolder folder;
  const io::Scene scene = io::parse_scene(
      "[channel]\nlength = 6.0\nwidth = 6.0\nwall_friction = 0.15\n[particles]\ncount = 168\npolydispersity = 0.0\n"
      "[measure]\nq6_cutoff = 1.4\nbin_dy = 0.5\n",
      "known.toml");
  const Simulation sim = known_configuration(scene);
  write_lammps_data(folder.file("known.data"), sim);
  std::ofstream(folder.file("in.granflow")) << lammps_deck(scene, LammpsSchedule{});
  std::filesystem::create_directories(folder.file("dumps"));
  // The measurement stage on the data file, zero steps: one dump of this very state.
  ASSERT_EQ(::granflow::testing::run_deck(folder.file(""),
                                          "-var stage measure -var read_data 1 -var state known.data -var steps 0 -var out end.restart"),
            0);
  const auto particles = index_lammps_dump(folder.file("dumps/particles.000000000000.dump"));
  const auto contacts = index_lammps_dump(folder.file("dumps/contacts.000000000000.dump"));
  const MeasurementFrame lammps = read_lammps_frame(scene, particles.at(0), &contacts.at(0));
  MeasurementFrame native;
  fill_frame(sim, true, native);
  ASSERT_EQ(lammps.size(), native.size());
  ASSERT_EQ(lammps.contacts.size(), native.contacts.size());
  std::size_t walls = 0, bases = 0;
  for (const ContactRecord& c : native.contacts) walls += c.branch.x == 0.0 && c.branch.y == 0.0, bases += !c.both_flowing;
  EXPECT_GT(walls, 10u);
  EXPECT_GT(bases - walls, 10u);  // base contacts (the base top is uneven)

  const BinGrid grid = BinGrid::make(6.0, 6.0, 5.0, 0.5, 1.0, 0.05);
  CoarseGrainOptions options;
  options.q6_rule = {1.4, 0.1};
  CrossSectionAccumulator a(grid, options), b(grid, options);
  a.add_sample(lammps);
  b.add_sample(native);
  const SetFields fa = a.finish(), fb = b.finish();
  for (const char* name : {"phi", "vx", "vy", "vz", "u_rms", "q6", "q6_local", "stress_xx", "stress_xy", "stress_xz",
                           "stress_yy", "stress_yz", "stress_zz", "pressure", "mu"}) {
    const io::SectionMap& x = fa.maps.at(name);
    const io::SectionMap& y = fb.maps.at(name);
    const double scale = y.array().isNaN().select(0.0, y.array().abs()).maxCoeff();
    ASSERT_GT(scale, 0.0) << name;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      if (std::isnan(y.data()[i])) {
        EXPECT_TRUE(std::isnan(x.data()[i])) << name << " bin " << i;
        continue;
      }
      EXPECT_NEAR(x.data()[i], y.data()[i], 1e-11 * scale) << name << " bin " << i;
    }
  }
}

// The contact-law mapping of the deck, step by step: from one settled, tilted state (contact
// histories zero in both engines; monodisperse, so every m_eff is nominal and the LAMMPS rates
// reproduce the native dashpots exactly) LAMMPS and the native engine follow one trajectory for
// 1000 steps. Measured: positions within 7.2e-7, velocities within 1.4e-4 (the dashpot time
// level, dem/README.md, and LAMMPS's setup step, which gives a contact that slides with no stored
// shear no tangential force; the step-0 forces agree to 1e-10 otherwise). Chaos is no excuse over
// 0.1 time units (it grows a perturbation ×6 there, ×1e8 over 1). A base damped √2 too strongly
// (a frozen base: LAMMPS's m_eff = m_i) gives 6.6e-6 and 6.6e-4, 3× and 2× the bounds; an O(1)
// force error far more.
TEST(LammpsEngine, FromOneStateBothEnginesFollowOneTrajectoryForAThousandSteps) {
  GRANFLOW_SKIP_WITHOUT_LAMMPS();
  ::granflow::testing::ScratchFolder folder;
  const io::Scene scene = io::parse_scene(
      "[channel]\nlength = 6.0\nwidth = 6.0\n[particles]\ncount = 200\npolydispersity = 0.0\n[run]\nsample_interval = 0.1\n",
      "trajectory.toml");
  Simulation settled = Simulation::channel(scene, 1);
  settle_untilted(settled, SettleOptions{});
  Model model = model_from_scene(scene);
  model.gravity = gravity_at_inclination(io::inclination_rad(scene.channel));
  ParticleState p = settled.particles();
  for (double& x : p.x) x -= model.length * std::floor(x / model.length);
  std::fill(p.wall_lo_shear.begin(), p.wall_lo_shear.end(), 0.0);
  std::fill(p.wall_hi_shear.begin(), p.wall_hi_shear.end(), 0.0);
  NeighbourList list;  // new: every pair and base history zero, as in the data file
  list.build(p, settled.base(), model.length, model.width, model.skin, 1);
  Simulation sim(model, std::move(p), settled.base(), std::move(list), 0.0, 0, settled.rng_state(), 1);
  // The first half kick uses the force of the current state (LAMMPS computes it in its setup).
  ParticleState& s = sim.mutable_particles();
  std::vector<double> f(6 * s.size(), 0.0);
  for_each_contact(sim, [&](const Contact& c) {
    const double r = std::sqrt(c.branch[0] * c.branch[0] + c.branch[1] * c.branch[1] + c.branch[2] * c.branch[2]);
    const double nx = -c.branch[0] / r, ny = -c.branch[1] / r, nz = -c.branch[2] / r;
    const double tx = ny * c.force[2] - nz * c.force[1], ty = nz * c.force[0] - nx * c.force[2],
                 tz = nx * c.force[1] - ny * c.force[0];  // n × F: the torque on i is −r_i n × F
    const auto add = [&](std::size_t i, double sign) {
      for (int a = 0; a < 3; ++a) f[6 * i + a] += sign * c.force[a];
      f[6 * i + 3] -= s.radius[i] * tx, f[6 * i + 4] -= s.radius[i] * ty, f[6 * i + 5] -= s.radius[i] * tz;
    };
    add(static_cast<std::size_t>(c.i), 1.0);
    if (c.kind == PartnerKind::particle) add(static_cast<std::size_t>(c.j), -1.0);
  });
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.fx[i] = f[6 * i] + s.mass[i] * model.gravity[0];
    s.fy[i] = f[6 * i + 1] + s.mass[i] * model.gravity[1];
    s.fz[i] = f[6 * i + 2] + s.mass[i] * model.gravity[2];
    s.tx[i] = f[6 * i + 3], s.ty[i] = f[6 * i + 4], s.tz[i] = f[6 * i + 5];
  }
  write_lammps_data(folder.file("state.data"), sim);
  std::ofstream(folder.file("in.granflow")) << lammps_deck(scene, LammpsSchedule{});
  std::filesystem::create_directories(folder.file("dumps"));
  ASSERT_EQ(::granflow::testing::run_deck(folder.file(""),
                                          "-var stage measure -var read_data 1 -var state state.data -var steps 1000 -var out end.restart"),
            0);
  sim.step(1000);
  const auto frames = index_lammps_dump(folder.file("dumps/particles.000000001000.dump"));
  const MeasurementFrame lammps = read_lammps_frame(scene, frames.at(0), nullptr);
  const ParticleState& q = sim.particles();
  ASSERT_EQ(lammps.size(), q.size());
  double dx = 0.0, dv = 0.0, v = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(q.id[i]);  // the LAMMPS frame is in id order
    const Vec3 &b = lammps.position[k], &w = lammps.velocity[k];
    const double ex = q.x[i] - b.x - model.length * std::round((q.x[i] - b.x) / model.length);
    dx = std::max({dx, std::abs(ex), std::abs(q.y[i] - b.y), std::abs(q.z[i] - b.z)});
    dv = std::max({dv, std::abs(q.vx[i] - w.x), std::abs(q.vy[i] - w.y), std::abs(q.vz[i] - w.z)});
    v = std::max({v, std::abs(q.vx[i]), std::abs(q.vy[i]), std::abs(q.vz[i])});
  }
  std::printf("after 1000 steps: max |Δx| = %.2e, max |Δv| = %.2e (max |v| = %.2e)\n", dx, dv, v);
  EXPECT_GT(v, 1e-2);  // the bed has started to move
  EXPECT_LT(dx, 2e-6);
  EXPECT_LT(dv, 3e-4);
}

TEST(LammpsEngine, DemCommandRunsTheStagedScheduleThroughLammps) {
  GRANFLOW_SKIP_WITHOUT_LAMMPS();
  ::granflow::testing::ScratchFolder folder;
  const std::string scene = folder.file("scene.toml"), out = folder.file("out.h5");
  std::ofstream(scene) << "[channel]\nlength = 6.0\nwidth = 6.0\n[particles]\ncount = 150\n"
                          "[run]\nsettle_time = 0.5\nmax_steady_wait = 0.5\nsets = 2\nset_time = 0.3\nsample_interval = 0.1\n";
  const auto r = ::granflow::testing::run_granflow("dem " + scene + " -o " + out + " --engine lammps --ranks 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("on 1 LAMMPS rank"));
  const io::Profiles p = io::read_profiles(out);
  EXPECT_THAT(p.measurement_notes.at("engine"), HasSubstr("LAMMPS"));
  EXPECT_GT(p.provenance.particle_steps_per_second, 0.0);
  EXPECT_GT(p.measurement.at("tilt_time"), 2.0);  // settled for at least min_time (+ relaxation)
  EXPECT_EQ(p.measurement.at("frames_left_out"), 0.0);
  for (const char* field : {"vx", "phi", "q6", "pressure", "stress_xy"}) EXPECT_TRUE(p.mean.count(field)) << field;
  // The bed carries its weight: the deepest flowing bins are dense and under pressure.
  EXPECT_GT(p.mean.at("phi")(1, 2), 0.4);
  EXPECT_GT(p.mean.at("pressure")(1, 2), 0.0);
  // The same run record as the native engine: each set's flow rate, their trend, the history the
  // steady-state test watched (KE and vx every 0.5 of the transient, from the tilt on).
  EXPECT_EQ(p.set_flow_rate.size(), 2);
  EXPECT_TRUE(p.measurement_notes.count("set_trend"));
  ASSERT_TRUE(p.history.count("flow_velocity"));
  EXPECT_GE(p.history.at("time").size(), 2);
  EXPECT_GT(p.history.at("flow_velocity").maxCoeff(), 0.0);
  // The work folder keeps the deck, logs and the last restart; the dumps were coarse-grained and removed.
  EXPECT_TRUE(std::filesystem::exists(out + ".lammps/in.granflow"));
  EXPECT_TRUE(std::filesystem::is_empty(out + ".lammps/dumps"));
}

// From a given settled state (LammpsRunOptions::settled) the LAMMPS run skips settling: its first
// flow stage reads that state as the data file, and the tilt is the state's time.
TEST(LammpsEngine, ARunFromASettledStateTiltsItWithoutSettling) {
  GRANFLOW_SKIP_WITHOUT_LAMMPS();
  ::granflow::testing::ScratchFolder folder;
  const io::Scene scene = io::parse_scene(
      "[channel]\nlength = 6.0\nwidth = 6.0\n[particles]\ncount = 150\n"
      "[run]\nsettle_time = 0.5\nmax_steady_wait = 0.0\nsets = 2\nset_time = 0.3\nsample_interval = 0.1\n",
      "settled.toml");
  Simulation bed = Simulation::channel(scene, 1);
  settle_untilted(bed, SettleOptions{});
  LammpsRunOptions options;
  options.work_folder = folder.file("run");
  options.settled = &bed;
  const io::Profiles p = run_lammps_profiles(scene, options);
  EXPECT_FALSE(std::filesystem::exists(folder.file("run/settle.log")));
  EXPECT_TRUE(std::filesystem::exists(folder.file("run/flow0.log")));
  EXPECT_EQ(p.measurement.at("tilt_time"), bed.time());
  EXPECT_EQ(p.measurement.at("frames_left_out"), 0.0);
  EXPECT_GT(p.mean.at("phi")(1, 2), 0.4);  // the settled bed, not a falling cloud
  Simulation other = Simulation::channel(io::parse_scene("[particles]\ncount = 100\n", "other.toml"), 1);
  options.settled = &other;
  EXPECT_THROW(run_lammps_profiles(scene, options), Error);
}

TEST(LammpsEngine, WithoutLammpsTheCommandSaysHowToInstallIt) {
  ::granflow::testing::ScratchFolder folder;
  const std::string scene = folder.file("scene.toml"), out = folder.file("out.h5");
  std::ofstream(scene) << "[particles]\ncount = 150\n";
  const std::string command = "PATH=" + folder.file("") + " " + std::string(GRANFLOW_BINARY) + " dem " + scene + " -o " +
                              out + " --engine lammps 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  char text[512] = {};
  const std::size_t n = fread(text, 1, sizeof text - 1, pipe);
  const int status = pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_EQ(std::string(text, n), "granflow: dem --engine lammps: lmp is not installed (make deps-lammps installs LAMMPS and "
                                  "Open MPI; --deck-only writes the deck without running it)\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  // --deck-only needs no LAMMPS.
  const auto deck = ::granflow::testing::run_granflow("dem " + scene + " -o " + out + " --engine lammps --deck-only --ranks 8");
  EXPECT_EQ(deck.exit_code, 0) << deck.output;
  EXPECT_TRUE(std::filesystem::exists(out + ".lammps/run.sh"));
}

}  // namespace
}  // namespace granflow::dem
