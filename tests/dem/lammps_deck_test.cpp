// The LAMMPS deck and data file of a scene, without running LAMMPS: the contact-law mapping,
// the atoms and masses of the data file, and the commands of the deck.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "../io/test_files.hpp"
#include "granflow/dem/lammps_deck.hpp"
#include "granflow/dem/lammps_run.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {
namespace {

using ::testing::HasSubstr;

io::Scene small_scene() {
  return io::parse_scene(
      "[channel]\nlength = 6.0\nwidth = 6.0\nwall_friction = 0.15\n[particles]\ncount = 150\n"
      "[run]\nsettle_time = 2.0\nsets = 3\nset_time = 1.0\nsample_interval = 0.1\n",
      "small.toml");
}

TEST(LammpsDeck, DashpotRatesGiveTheNativeDampingAtTheNominalMasses) {
  const Model model = model_from_scene(small_scene());
  // Native coefficient γn m_eff = a_n √(kn m_eff); LAMMPS: rate · m_eff.
  for (double m_eff : {0.5, 1.0}) {
    const LammpsGranularLaw l = lammps_granular_law(model.particle_law, m_eff);
    const double native = model.particle_law.damping_factor * std::sqrt(model.particle_law.kn * m_eff);
    EXPECT_NEAR(l.gamma_n * m_eff, native, 1e-12 * native);
    EXPECT_NEAR(l.gamma_t, 0.5 * l.gamma_n, 1e-12);
    EXPECT_EQ(l.kt, model.particle_law.kt);
  }
  // e = 0.88, kn = 2e5, m_eff = 1/2: γn = 51.4 (the paper's "γn = 50 gives e ≈ 0.88").
  EXPECT_NEAR(lammps_granular_law(model.particle_law, 0.5).gamma_n, 51.4, 0.05);
  // Base spheres of mass (1 + √2) m: LAMMPS's m_eff times the pair rate is the native wall value.
  const double m = 1.0, mb = lammps_base_mass_ratio() * m;
  const double lammps_base = lammps_granular_law(model.particle_law, 0.5 * m).gamma_n * m * mb / (m + mb);
  const double native_base = model.particle_law.damping_factor * std::sqrt(model.particle_law.kn * m);
  EXPECT_NEAR(lammps_base, native_base, 1e-12 * native_base);
}

TEST(LammpsDeck, DataFileHoldsTheNativeInitialStateExactly) {
  ::granflow::testing::ScratchFolder folder;
  const io::Scene scene = small_scene();
  const Simulation sim = Simulation::channel(scene, 1);
  write_lammps_data(folder.file("scene.data"), sim);
  std::ifstream in(folder.file("scene.data"));
  std::string line;
  std::size_t atoms = 0;
  std::map<int, std::vector<double>> rows;  // id → type diameter density x y z
  bool in_atoms = false;
  while (std::getline(in, line)) {
    if (line.find(" atoms") != std::string::npos && !in_atoms) atoms = std::stoul(line);
    if (line.rfind("Atoms", 0) == 0) in_atoms = true;
    else if (line.rfind("Velocities", 0) == 0) in_atoms = false;
    else if (in_atoms && !line.empty()) {
      std::istringstream r(line);
      int id;
      std::vector<double> v(6);
      r >> id >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5];
      rows[id] = v;
    }
  }
  const ParticleState& s = sim.particles();
  ASSERT_EQ(atoms, s.size() + sim.base().size());
  ASSERT_EQ(rows.size(), atoms);
  constexpr double pi = 3.14159265358979323846;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& v = rows.at(static_cast<int>(s.id[i]) + 1);
    EXPECT_EQ(v[0], 1.0);
    EXPECT_EQ(v[1], 2.0 * s.radius[i]);  // %.17g: the same double
    EXPECT_EQ(v[3], s.x[i]);
    EXPECT_EQ(v[4], s.y[i]);
    EXPECT_EQ(v[5], s.z[i]);
    // LAMMPS's mass ρ π d³/6 is granflow's.
    EXPECT_NEAR(v[2] * pi * v[1] * v[1] * v[1] / 6.0, s.mass[i], 1e-15);
  }
  const auto& base = rows.at(static_cast<int>(s.size()) + 1);
  EXPECT_EQ(base[0], 2.0);
  EXPECT_EQ(base[3], sim.base().x[0]);
}

TEST(LammpsDeck, DeckHasTheScenesLawWallsGravityAndStages) {
  const io::Scene scene = small_scene();
  LammpsSchedule schedule;
  schedule.transient_time = scene.run.settle_time;
  const std::string deck = lammps_deck(scene, schedule);
  const Model model = model_from_scene(scene);
  const LammpsGranularLaw pair = lammps_granular_law(model.particle_law, 0.5);
  const LammpsGranularLaw wall = lammps_granular_law(model.wall_law, 1.0);
  char text[200];
  std::snprintf(text, sizeof text, "pair_style      gran/hooke/history 200000 57142.857142857138 %.17g %.17g 0.5 1",
                pair.gamma_n, pair.gamma_t);
  EXPECT_THAT(deck, HasSubstr(text));
  std::snprintf(text, sizeof text, "wall/gran hooke/history 200000 57142.857142857138 %.17g %.17g 0.14999999999999999 1 zplane -3 3 contacts",
                wall.gamma_n, wall.gamma_t);
  EXPECT_THAT(deck, HasSubstr(text));
  EXPECT_THAT(deck, HasSubstr("boundary        p f f"));
  EXPECT_THAT(deck, HasSubstr("neigh_modify    delay 0 every 1 check yes exclude group base base"));
  EXPECT_THAT(deck, HasSubstr("gravity 1.0 vector 0.46947156278589081 -0.88294759285892699 0"));  // β = 28°
  EXPECT_THAT(deck, HasSubstr("timestep        0.0001\n"));
  EXPECT_THAT(deck, HasSubstr("timestep        0.00030000000000000003\n"));  // settling: 3 dt, kn/10
  EXPECT_THAT(deck, HasSubstr("gran/hooke/history 20000 5714.2857142857138"));
  EXPECT_THAT(deck, HasSubstr("variable        steps index 20000\n"));  // settle_time / dt
  EXPECT_THAT(deck, HasSubstr("dump            particles all custom 1000 "));  // sample_interval / dt
  for (const char* stage : {"label           settle\n", "label           flow\n", "label           measure\n"})
    EXPECT_THAT(deck, HasSubstr(stage));
}

TEST(LammpsDeck, DeckOnlyFolderHasARunScriptForAFixedSchedule) {
  ::granflow::testing::ScratchFolder folder;
  const io::Scene scene = small_scene();
  write_lammps_work_folder(scene, folder.file("work"), 64);
  for (const char* f : {"in.granflow", "scene.data", "run.sh", "scene.toml"})
    EXPECT_TRUE(std::filesystem::exists(folder.file("work/") + f)) << f;
  std::ifstream script(folder.file("work/run.sh"));
  std::stringstream text;
  text << script.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("RANKS=${RANKS:-64}"));
  EXPECT_THAT(text.str(), HasSubstr("-var stage flow -var state settled.restart -var reset_clock 1 -var steps 20000"));
  EXPECT_THAT(text.str(), HasSubstr("-var stage measure -var state flowing.restart -var reset_clock 1 -var steps 30000"));
  EXPECT_THAT(text.str(), HasSubstr("granflow profiles dumps/*.dump --scene scene.toml"));
  EXPECT_EQ(io::scene_to_toml(io::read_scene_file(folder.file("work/scene.toml"))), io::scene_to_toml(scene));
}

}  // namespace
}  // namespace granflow::dem
