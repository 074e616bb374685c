// LAMMPS dumps as measurement frames, on small hand-made dumps: columns by name, contacts from the
// flowing particle's side, periodic branches, sidewall contacts; and `granflow profiles` errors
// (missing, truncated, wrong atom count) as one line naming the file and line, exit code 1.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../cli/run_granflow.hpp"
#include "../io/test_files.hpp"
#include "granflow/dem/lammps_dump.hpp"
#include "granflow/dem/lammps_profiles.hpp"
#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

using ::testing::HasSubstr;

const char* kScene = "[channel]\nlength = 6.0\nwidth = 4.0\n[particles]\ncount = 2\n"
                     "[run]\ndt = 0.001\nsets = 1\nset_time = 0.002\nsample_interval = 0.001\n[measure]\nq6_cutoff = 1.4\n";

// Atoms 1, 2 flowing (atom 1 touches the wall z = −2 and, across x = 0, atom 2), atom 3 base.
std::string particles_frame(long step, int flowing = 2) {
  std::string s = "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(flowing + 1) +
                  "\nITEM: BOX BOUNDS pp ff ff\n0 6\n-2 20\n-2 2\n"
                  "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz diameter mass f_walls[1] f_walls[2] "
                  "f_walls[3] f_walls[4] f_walls[5] f_walls[6] f_walls[7] f_walls[8]\n"
                  "1 1 0.2 1.0 -1.6 0.5 0 0 0 0 0 1 1 1 0 0 100 0.2 1.0 -2 0.5\n";
  if (flowing > 1) s += "2 1 5.3 1.1 -1.5 0.3 0.1 0 0 0 0 1 1 0 0 0 0 0 0 0 0\n";
  s += "3 2 5.4 0.2 -1.4 0 0 0 0 0 0 1 2.414 0 0 0 0 0 0 0 0\n";
  return s;
}

// Pair 1–2 (normal 10, tangential 1 along y on atom 1) and 3–2 (the base atom first).
std::string contacts_frame(long step) {
  return "ITEM: TIMESTEP\n" + std::to_string(step) +
         "\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS pp ff ff\n0 6\n-2 20\n-2 2\n"
         "ITEM: ENTRIES c_contact_ids[1] c_contact_ids[2] c_contact_force[1] c_contact_force[2] c_contact_force[3] "
         "c_contact_force[4] c_contact_force[5] c_contact_force[6]\n"
         "1 2 10 -1 -1 0 1 0\n"
         "3 2 0 -5 0 0.5 0 0\n";
}

struct Files {
  ::granflow::testing::ScratchFolder folder;
  std::string scene = folder.file("scene.toml");
  Files() { std::ofstream(scene) << kScene; }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(folder.file(name)) << text;
    return folder.file(name);
  }
};

TEST(LammpsDump, FrameHasFlowingParticlesAndEveryContactFromTheFlowingSide) {
  Files f;
  const io::Scene scene = io::read_scene_file(f.scene);
  const auto p = index_lammps_dump(f.write("p.dump", particles_frame(7)));
  const auto c = index_lammps_dump(f.write("c.dump", contacts_frame(7)));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].step, 7);
  EXPECT_EQ(c[0].kind, LammpsDumpKind::contacts);
  const MeasurementFrame frame = read_lammps_frame(scene, p[0], &c[0]);
  EXPECT_DOUBLE_EQ(frame.time, 0.007);
  ASSERT_EQ(frame.size(), 2u);
  EXPECT_EQ(frame.position[1].x, 5.3);
  EXPECT_EQ(frame.velocity[1].y, 0.1);
  ASSERT_EQ(frame.contacts.size(), 3u);
  // Sidewall: force on 1, branch x_1 − contact point.
  const ContactRecord& wall = frame.contacts[0];
  EXPECT_EQ(wall.force.z, 100.0);
  EXPECT_NEAR(wall.branch.z, 0.4, 1e-15);
  EXPECT_FALSE(wall.both_flowing);
  // Pair 1–2 across x = 0: force normal + tangential, branch to the nearest image of 2 (x = −0.7).
  const ContactRecord& pair = frame.contacts[1];
  EXPECT_EQ(pair.force.x, 10.0);
  EXPECT_EQ(pair.force.y, 0.0);
  EXPECT_NEAR(pair.branch.x, 0.9, 1e-12);
  EXPECT_NEAR(pair.branch.y, -0.1, 1e-12);
  EXPECT_TRUE(pair.both_flowing);
  // Base 3 first: recorded from particle 2, force reversed, branch x_2 − x_3.
  const ContactRecord& base = frame.contacts[2];
  EXPECT_EQ(base.force.x, -0.5);
  EXPECT_EQ(base.force.y, 5.0);
  EXPECT_NEAR(base.branch.y, 0.9, 1e-12);
  EXPECT_EQ(base.centre.x, 5.3);
  EXPECT_FALSE(base.both_flowing);
}

// granflow's snapshots: "ITEM: TIME" before the step (the frame's time, not step · dt) and no
// mass column (m = π d³/6, the unit particle density). A time that is not a number is an error
// naming the line.
TEST(LammpsDump, FrameTimeFromItsTimeItemAndMassFromItsDiameterWithoutAMassColumn) {
  Files f;
  const io::Scene scene = io::read_scene_file(f.scene);
  const std::string header = "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff ff\n0 6\n-2 20\n-2 2\n"
                             "ITEM: ATOMS id type x y z vx vy vz diameter\n1 1 0.2 1.0 -1.6 0 0 0 1.1\n2 1 3 1 0 0 0 0 1\n";
  const auto p = index_lammps_dump(f.write("t.dump", "ITEM: TIME\n3.25\n" + header));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].step, 7);
  ASSERT_TRUE(p[0].time.has_value());
  const MeasurementFrame frame = read_lammps_frame(scene, p[0], nullptr);
  EXPECT_EQ(frame.time, 3.25);
  EXPECT_DOUBLE_EQ(frame.mass[0], 3.14159265358979323846 / 6.0 * 1.1 * 1.1 * 1.1);
  try {
    index_lammps_dump(f.write("bad.dump", "ITEM: TIME\nsoon\n" + header));
    FAIL() << "an unreadable time";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.dump:2: expected the time"));
  }
}

TEST(LammpsDump, FramesSplitIntoSetsAfterTheFirstAndACoverageGapIsAnError) {
  Files f;
  const io::Scene scene = io::read_scene_file(f.scene);
  LammpsDumpMeasurement short_run(scene);
  short_run.add_dumps({f.write("a.dump", particles_frame(0) + particles_frame(1)),
                       f.write("b.dump", contacts_frame(0) + contacts_frame(1))});
  try {
    short_run.finish();
    FAIL() << "a run shorter than sets × set_time was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cover 0.001000 time units"));
  }
  LammpsDumpMeasurement run(scene);
  run.add_dumps({f.write("c.dump", contacts_frame(0) + contacts_frame(1) + contacts_frame(2)),
                 f.write("d.dump", particles_frame(0) + particles_frame(1) + particles_frame(2))});
  const io::Profiles p = run.finish();
  EXPECT_EQ(p.measurement.at("q6_cutoff"), 1.4);
  EXPECT_EQ(p.measurement_notes.at("engine"), "lammps");
  EXPECT_TRUE(p.mean.count("phi") && p.mean.count("stress_xy"));
}

using ::granflow::testing::run_granflow;

TEST(LammpsDump, ProfilesCommandErrorsNameTheFileAndLine) {
  Files f;
  const std::string out = f.folder.file("out.h5");
  const auto missing = run_granflow("profiles " + f.folder.file("none.dump") + " --scene " + f.scene + " -o " + out);
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.output, "granflow: " + f.folder.file("none.dump") + ": cannot open the dump file\n");

  std::string frame = particles_frame(0);
  const std::string cut = f.write("cut.dump", frame.substr(0, frame.rfind("3 2")));
  const auto truncated = run_granflow("profiles " + cut + " --scene " + f.scene + " -o " + out);
  EXPECT_EQ(truncated.exit_code, 1);
  EXPECT_EQ(truncated.output, "granflow: " + cut + ":11: truncated dump: the file ends where row 3 of 3 of the frame "
                              "of step 0 should follow\n");

  const std::string one = f.write("one.dump", particles_frame(0, 1));
  const auto count = run_granflow("profiles " + one + " --scene " + f.scene + " -o " + out);
  EXPECT_EQ(count.exit_code, 1);
  EXPECT_EQ(count.output, "granflow: " + one + ":1: the frame of step 0 has 1 flowing (type 1) atoms, the scene " +
                              f.scene + " has 2\n");
  EXPECT_FALSE(std::filesystem::exists(out));

  const auto help = run_granflow("profiles --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("--scene"));
}

}  // namespace
}  // namespace granflow::dem
