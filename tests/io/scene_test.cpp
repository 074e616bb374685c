#include "granflow/io/scene.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "granflow/io/error.hpp"

namespace granflow::io {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& toml) {
  try {
    parse_scene(toml, "s.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scene, DefaultsAreThePapersBaseCase) {
  Scene s = parse_scene("");
  EXPECT_EQ(s.channel.length, 20.0);
  EXPECT_EQ(s.channel.width, 10.0);
  EXPECT_EQ(s.channel.inclination_deg, 28.0);
  EXPECT_EQ(s.channel.wall_friction, 0.1);
  EXPECT_EQ(s.channel.base_thickness, 1.2);
  EXPECT_EQ(s.particles.count, 9000);
  EXPECT_EQ(s.particles.diameter, 1.0);
  EXPECT_EQ(s.particles.polydispersity, 0.05);
  EXPECT_EQ(s.particles.friction, 0.5);
  EXPECT_EQ(s.particles.restitution, 0.88);
  EXPECT_EQ(s.particles.kn, 2e5);
  EXPECT_DOUBLE_EQ(s.particles.kt_over_kn, 2.0 / 7.0);
  EXPECT_EQ(s.particles.gamma_t_over_gamma_n, 0.5);
  EXPECT_EQ(s.run.dt, 1e-4);
  EXPECT_EQ(s.run.sets, 4);
  EXPECT_FALSE(s.continuum.height.has_value());
  EXPECT_EQ(s.continuum.method, SolverMethod::automatic);
}

TEST(Scene, FullFileIsRead) {
  Scene s = parse_scene(R"(
[channel]
length = 10
width = 8.5
inclination_deg = 25.0
wall_friction = 0.15
base_thickness = 1.2
[particles]
count = 4500
diameter = 1.0
polydispersity = 0.0
friction = 0.4
restitution = 0.5
kn = 1e5
kt_over_kn = 0.3
gamma_t_over_gamma_n = 0.0
[run]
dt = 5e-5
settle_time = 10
sets = 2
set_time = 3.5
seed = 42
sample_interval = 0.1
max_steady_wait = 100
[measure]
bin_dy = 0.5
bin_dz = 2
fine_dy = 0.1
fields = ["vx", "phi", "q6"]
q6_cutoff = 1.4
q6_layer_height = 0.2
shear_rate_scheme = "forward"
[continuum]
ny = 40
nz = 20
method = "kinsol"
tolerance = 1e-8
height = 30.5
wall_condition = "no_slip"
stretching = 0.5
)");
  EXPECT_EQ(s.channel.length, 10.0);
  EXPECT_EQ(s.channel.width, 8.5);
  EXPECT_EQ(s.channel.inclination_deg, 25.0);
  EXPECT_EQ(s.channel.wall_friction, 0.15);
  EXPECT_EQ(s.particles.count, 4500);
  EXPECT_EQ(s.particles.polydispersity, 0.0);
  EXPECT_EQ(s.particles.restitution, 0.5);
  EXPECT_EQ(s.particles.kn, 1e5);
  EXPECT_EQ(s.particles.gamma_t_over_gamma_n, 0.0);
  EXPECT_EQ(s.run.dt, 5e-5);
  EXPECT_EQ(s.run.sets, 2);
  EXPECT_EQ(s.run.set_time, 3.5);
  EXPECT_EQ(s.run.seed, 42);
  EXPECT_EQ(s.measure.bin_dy, 0.5);
  EXPECT_EQ(s.measure.fields, (std::vector<std::string>{"vx", "phi", "q6"}));
  EXPECT_EQ(s.measure.q6_cutoff, 1.4);
  EXPECT_EQ(s.measure.shear_rate_scheme, ShearRateScheme::forward);
  EXPECT_EQ(s.continuum.ny, 40);
  EXPECT_EQ(s.continuum.method, SolverMethod::kinsol);
  ASSERT_TRUE(s.continuum.height.has_value());
  EXPECT_EQ(*s.continuum.height, 30.5);
  EXPECT_EQ(s.continuum.wall_condition, WallCondition::no_slip);
}

TEST(Scene, UnknownKeyIsNamed) {
  EXPECT_EQ(error_of("[channel]\nwidht = 3\n"), "s.toml: unknown key 'channel.widht'");
  EXPECT_THAT(error_of("[chanel]\nwidth = 3\n"), HasSubstr("s.toml: unknown table [chanel]"));
  EXPECT_THAT(error_of("width = 3\n"), HasSubstr("unknown key 'width'"));
}

// --set SECTION.KEY=VALUE: replaces or adds a key before the checks, which then name the override;
// the scene's text is the whole result, and reads back as the same scene.
TEST(Scene, OverridesAreCheckedLikeTheFile) {
  const Scene s = parse_scene("[channel]\nwall_friction = 0.1\n", "s.toml",
                              {"channel.wall_friction=0.2", "continuum.wall_condition=frictionless", "continuum.ny=24"});
  EXPECT_EQ(s.channel.wall_friction, 0.2);
  EXPECT_EQ(s.continuum.wall_condition, WallCondition::frictionless);
  EXPECT_EQ(s.continuum.ny, 24);
  EXPECT_EQ(s.source, "s.toml");
  const Scene again = parse_scene(s.toml, "again.toml");
  EXPECT_EQ(again.channel.wall_friction, 0.2);
  EXPECT_EQ(again.continuum.ny, 24);
  auto error_with = [](const std::string& assignment) {
    try {
      parse_scene("", "s.toml", {assignment});
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_with("continuum.ny=-3"), HasSubstr("s.toml with --set continuum.ny=-3: continuum.ny"));
  EXPECT_THAT(error_with("continuum.colour=5"), HasSubstr("unknown key 'continuum.colour'"));
  EXPECT_EQ(error_with("ny=5"), "--set ny=5: expected SECTION.KEY=VALUE (e.g. continuum.ny=80)");
  EXPECT_EQ(error_with("continuum.ny"), "--set continuum.ny: expected SECTION.KEY=VALUE (e.g. continuum.ny=80)");
  EXPECT_EQ(error_with("a.b.c=1"), "--set a.b.c=1: expected SECTION.KEY=VALUE (e.g. continuum.ny=80)");
  EXPECT_EQ(error_with("continuum.ny="), "--set continuum.ny=: the value is empty");
  EXPECT_THAT(error_with("channel.width=ten"), HasSubstr("channel.width must be a number, got a string"));
}

TEST(Scene, RheologyModelAndAmplitude) {
  const Scene s = parse_scene("[continuum]\nrheology = \"nonlocal\"\nnonlocal_amplitude = 0.6\n", "s.toml");
  EXPECT_EQ(s.continuum.rheology, RheologyModel::nonlocal);
  EXPECT_EQ(s.continuum.nonlocal_amplitude, 0.6);
  EXPECT_EQ(parse_scene("", "s.toml").continuum.rheology, RheologyModel::local);
  EXPECT_THAT(error_of("[continuum]\nrheology = \"fluid\"\n"), HasSubstr("continuum.rheology"));
  EXPECT_THAT(error_of("[continuum]\nnonlocal_amplitude = 0\n"), HasSubstr("continuum.nonlocal_amplitude"));
  EXPECT_EQ(parse_scene("[continuum]\nnonlocal_amplitude = 0.5\nnonlocal_amplitude_ordered = 0.25\n", "s.toml")
                .continuum.nonlocal_amplitude_ordered,
            0.25);
  EXPECT_THAT(error_of("[continuum]\nnonlocal_amplitude_ordered = 0.25\n"),
              HasSubstr("continuum.nonlocal_amplitude_ordered is set without continuum.nonlocal_amplitude"));
  EXPECT_THAT(error_of("[continuum]\nnonlocal_amplitude_ordered = -1\n"),
              HasSubstr("continuum.nonlocal_amplitude_ordered"));
  EXPECT_EQ(parse_scene("", "s.toml").continuum.nonlocal_solver, NonlocalSolver::fixed_point);
  EXPECT_EQ(parse_scene("[continuum]\nnonlocal_solver = \"newton\"\n", "s.toml").continuum.nonlocal_solver,
            NonlocalSolver::newton);
  EXPECT_THAT(error_of("[continuum]\nnonlocal_solver = \"picard\"\n"),
              HasSubstr("continuum.nonlocal_solver"));
}

TEST(Scene, OrderStart) {
  EXPECT_EQ(parse_scene("", "s.toml").continuum.order_start, OrderStart::flow);
  EXPECT_EQ(parse_scene("[continuum]\norder_start = \"ordered\"\n", "s.toml").continuum.order_start,
            OrderStart::ordered);
  EXPECT_EQ(parse_scene("[continuum]\norder_start = \"disordered\"\n", "s.toml").continuum.order_start,
            OrderStart::disordered);
  EXPECT_THAT(error_of("[continuum]\norder_start = \"crystal\"\n"),
              HasSubstr("continuum.order_start"));
}

TEST(Scene, WallLaw) {
  EXPECT_EQ(parse_scene("", "s.toml").continuum.wall_law, WallLaw::constant_ratio);
  EXPECT_EQ(parse_scene("[continuum]\nwall_law = \"lateral_stress\"\n", "s.toml").continuum.wall_law,
            WallLaw::lateral_stress);
  EXPECT_THAT(error_of("[continuum]\nwall_law = \"slip\"\n"), HasSubstr("continuum.wall_law"));
  // It survives the scene's own TOML
  const Scene s = parse_scene("[continuum]\nwall_law = \"lateral_stress\"\n", "s.toml");
  EXPECT_EQ(parse_scene(scene_to_toml(s), "back.toml").continuum.wall_law, WallLaw::lateral_stress);
}

TEST(Scene, WrongTypeIsNamed) {
  EXPECT_EQ(error_of("[channel]\nwidth = \"ten\"\n"), "s.toml: channel.width must be a number, got a string");
  EXPECT_EQ(error_of("[particles]\ncount = 10.5\n"), "s.toml: particles.count must be an integer, got a float");
  EXPECT_EQ(error_of("[continuum]\nmethod = 3\n"), "s.toml: continuum.method must be a string, got an integer");
  EXPECT_EQ(error_of("[measure]\nfields = \"vx\"\n"),
            "s.toml: measure.fields must be an array of strings, got a string");
  EXPECT_EQ(error_of("channel = 3\n"), "s.toml: 'channel' must be a table [channel]");
}

struct RangeCase {
  std::string toml;
  std::string message;
  friend void PrintTo(const RangeCase& c, std::ostream* os) { *os << c.message; }
};

class SceneRange : public ::testing::TestWithParam<RangeCase> {};

TEST_P(SceneRange, IsRejectedWithKeyValueAndRange) { EXPECT_EQ(error_of(GetParam().toml), GetParam().message); }

INSTANTIATE_TEST_SUITE_P(
    EveryCheck, SceneRange,
    ::testing::Values(
        RangeCase{"[channel]\nlength = 0\n", "s.toml: channel.length = 0 is outside its allowed range (0, inf)"},
        RangeCase{"[channel]\nwidth = -1\n", "s.toml: channel.width = -1 is outside its allowed range (0, inf)"},
        RangeCase{"[channel]\ninclination_deg = 90\n",
                  "s.toml: channel.inclination_deg = 90 is outside its allowed range [0, 90)"},
        RangeCase{"[channel]\ninclination_deg = -1\n",
                  "s.toml: channel.inclination_deg = -1 is outside its allowed range [0, 90)"},
        RangeCase{"[channel]\nwall_friction = -0.1\n",
                  "s.toml: channel.wall_friction = -0.1 is outside its allowed range [0, inf)"},
        RangeCase{"[channel]\nbase_thickness = 0\n",
                  "s.toml: channel.base_thickness = 0 is outside its allowed range (0, inf)"},
        RangeCase{"[particles]\ncount = 0\n", "s.toml: particles.count = 0 is outside its allowed range [1, 1e+08]"},
        RangeCase{"[particles]\ndiameter = 0\n", "s.toml: particles.diameter = 0 is outside its allowed range (0, inf)"},
        RangeCase{"[particles]\npolydispersity = 1\n",
                  "s.toml: particles.polydispersity = 1 is outside its allowed range [0, 1)"},
        RangeCase{"[particles]\nfriction = -1\n", "s.toml: particles.friction = -1 is outside its allowed range [0, inf)"},
        RangeCase{"[particles]\nrestitution = 0\n",
                  "s.toml: particles.restitution = 0 is outside its allowed range (0, 1]"},
        RangeCase{"[particles]\nrestitution = 1.1\n",
                  "s.toml: particles.restitution = 1.1 is outside its allowed range (0, 1]"},
        RangeCase{"[particles]\nkn = nan\n", "s.toml: particles.kn = nan is outside its allowed range (0, inf)"},
        RangeCase{"[particles]\nkt_over_kn = -0.1\n",
                  "s.toml: particles.kt_over_kn = -0.1 is outside its allowed range [0, inf)"},
        RangeCase{"[particles]\ngamma_t_over_gamma_n = -1\n",
                  "s.toml: particles.gamma_t_over_gamma_n = -1 is outside its allowed range [0, inf)"},
        RangeCase{"[run]\ndt = 0\n", "s.toml: run.dt = 0 is outside its allowed range (0, 0.1]"},
        RangeCase{"[run]\nsettle_time = -1\n", "s.toml: run.settle_time = -1 is outside its allowed range [0, inf)"},
        RangeCase{"[run]\nsets = 0\n", "s.toml: run.sets = 0 is outside its allowed range [1, 1e+06]"},
        RangeCase{"[run]\nset_time = 0\n", "s.toml: run.set_time = 0 is outside its allowed range (0, inf)"},
        RangeCase{"[run]\nseed = -1\n", "s.toml: run.seed = -1 is outside its allowed range [0, 9.2e+18]"},
        RangeCase{"[run]\nsample_interval = 0\n",
                  "s.toml: run.sample_interval = 0 is outside its allowed range (0, inf)"},
        RangeCase{"[run]\nmax_steady_wait = -1\n",
                  "s.toml: run.max_steady_wait = -1 is outside its allowed range [0, inf)"},
        RangeCase{"[measure]\nbin_dy = 0\n", "s.toml: measure.bin_dy = 0 is outside its allowed range (0, inf)"},
        RangeCase{"[measure]\nbin_dz = -2\n", "s.toml: measure.bin_dz = -2 is outside its allowed range (0, inf)"},
        RangeCase{"[measure]\nfine_dy = 0\n", "s.toml: measure.fine_dy = 0 is outside its allowed range (0, inf)"},
        RangeCase{"[measure]\nq6_cutoff = -1\n", "s.toml: measure.q6_cutoff = -1 is outside its allowed range [0, inf)"},
        RangeCase{"[measure]\nq6_layer_height = 0\n",
                  "s.toml: measure.q6_layer_height = 0 is outside its allowed range (0, inf)"},
        RangeCase{"[measure]\nfields = [\"vx\", \"speed\"]\n",
                  "s.toml: measure.fields has unknown field \"speed\" (known: vx, vy, vz, phi, q6, q6_local, u_rms, "
                  "pressure, shear_stress, mu, shear_rate, inertial_number, stress_xx, stress_xy, stress_xz, "
                  "stress_yy, stress_yz, stress_zz, number_density)"},
        RangeCase{"[measure]\nshear_rate_scheme = \"backward\"\n",
                  "s.toml: measure.shear_rate_scheme = \"backward\" is not one of central, forward"},
        RangeCase{"[continuum]\nny = 1\n", "s.toml: continuum.ny = 1 is outside its allowed range [2, 100000]"},
        RangeCase{"[continuum]\nnz = 0\n", "s.toml: continuum.nz = 0 is outside its allowed range [1, 100000]"},
        RangeCase{"[continuum]\nmethod = \"ida\"\n", "s.toml: continuum.method = \"ida\" is not one of auto, kinsol, cvode"},
        RangeCase{"[continuum]\ntolerance = 0\n", "s.toml: continuum.tolerance = 0 is outside its allowed range (0, 1)"},
        RangeCase{"[continuum]\nheight = -5\n", "s.toml: continuum.height = -5 is outside its allowed range (0, inf)"},
        RangeCase{"[continuum]\nwall_condition = \"sticky\"\n",
                  "s.toml: continuum.wall_condition = \"sticky\" is not one of coulomb, no_slip, frictionless"},
        RangeCase{"[continuum]\nstretching = 1\n",
                  "s.toml: continuum.stretching = 1 is outside its allowed range [0, 1)"},
        RangeCase{"[continuum]\nregularisation = -1e-6\n",
                  "s.toml: continuum.regularisation = -1e-06 is outside its allowed range [0, inf)"},
        RangeCase{"[continuum]\nphi_floor = 1\n",
                  "s.toml: continuum.phi_floor = 1 is outside its allowed range [0, 1)"},
        RangeCase{"[continuum]\nbreakdown = \"floor\"\n",
                  "s.toml: continuum.breakdown = \"floor\" is not one of fail, extend"}));

TEST(Scene, SyntaxErrorNamesLine) {
  EXPECT_THAT(error_of("[channel]\nwidth = = 3\n"), HasSubstr("s.toml:2:"));
}

TEST(Scene, MissingFileIsNamed) {
  try {
    read_scene_file("/nonexistent/scene.toml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/scene.toml: cannot open scene file");
  }
}

TEST(Scene, TomlOutputParsesBackToTheSameValues) {
  Scene s = parse_scene("[channel]\nwidth = 7.25\n[continuum]\nheight = 12.0\n[measure]\nfields = [\"vx\"]\n");
  Scene back = parse_scene(scene_to_toml(s));
  EXPECT_EQ(scene_values(back), scene_values(s));
  EXPECT_EQ(back.channel.width, 7.25);
  EXPECT_EQ(*back.continuum.height, 12.0);
}

TEST(Scene, ValuesListEveryKeyOnce) {
  auto values = scene_values(parse_scene(""));
  std::set<std::string> keys;
  for (const auto& [k, v] : values) EXPECT_TRUE(keys.insert(k).second) << k;
  EXPECT_TRUE(keys.count("channel.inclination_deg"));
  EXPECT_TRUE(keys.count("particles.kt_over_kn"));
  EXPECT_FALSE(keys.count("continuum.height"));  // unset optional
}

}  // namespace
}  // namespace granflow::io
