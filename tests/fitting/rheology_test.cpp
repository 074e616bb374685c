// The rheology laws, their q6 interpolation and the rheology file.
#include "granflow/fitting/rheology.hpp"

#include <gmock/gmock.h>
#include <cmath>
#include <gtest/gtest.h>

#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/error.hpp"

namespace granflow::fitting {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kTable1 = GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json";

TEST(Rheology, MuIsBetweenMuSAndMuMAndHalfwayAtI0) {
  RheologyParameters p{0.08, 0.38, 0.73, 0.38, 0.59, 0.18, 1.18};
  EXPECT_DOUBLE_EQ(friction_coefficient(0.0, p.mu_s, p.mu_m, p.I0), 0.38);
  EXPECT_DOUBLE_EQ(friction_coefficient(p.I0, p.mu_s, p.mu_m, p.I0), 0.5 * (0.38 + 0.73));
  EXPECT_NEAR(friction_coefficient(1e12, p.mu_s, p.mu_m, p.I0), 0.73, 1e-12);
  // μ(I) inverts to I(μ).
  double mu = std::tan(28.0 * M_PI / 180.0);
  double I = inertial_number_for_friction(mu, p);
  EXPECT_NEAR(friction_coefficient(I, p.mu_s, p.mu_m, p.I0), mu, 1e-14);
}

TEST(Rheology, PhiFollowsThePowerLaw) {
  EXPECT_DOUBLE_EQ(volume_fraction(0.0, 0.59, 0.18, 1.18), 0.59);
  EXPECT_NEAR(volume_fraction(0.5, 0.59, 0.18, 1.18), 0.59 - 0.18 * std::pow(0.5, 1.18), 1e-15);
}

TEST(Rheology, InterpolationIsLinearInQ6AndHitsBothStates) {
  RheologyFile f = read_rheology_file(kTable1);
  const Rheology& r = f.rheology;
  EXPECT_DOUBLE_EQ(r.at(0.08).mu_s, 0.38);
  EXPECT_DOUBLE_EQ(r.at(0.94).mu_s, 0.33);
  EXPECT_DOUBLE_EQ(r.at(0.94).phi_max, 0.67);
  double mid = 0.5 * (0.08 + 0.94);
  EXPECT_NEAR(r.at(mid).mu_m, 0.5 * (0.73 + 0.56), 1e-15);
  EXPECT_NEAR(r.at(mid).a, 0.5 * (0.18 + 0.08), 1e-15);
  EXPECT_DOUBLE_EQ(r.at(mid).I0, 0.38);  // equal in both states
  EXPECT_NEAR(r.mu(0.1, 0.94), 0.33 + 0.23 * 0.1 / 0.48, 1e-15);
}

std::string parse_error(const std::string& json) {
  try {
    parse_rheology(json, "r.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(RheologyFile, RoundTripKeepsEveryValue) {
  RheologyFile f = read_rheology_file(kTable1);
  f.disordered_fit.standard_error["mu_s"] = 0.01;
  f.disordered_fit.n_points = 120;
  f.disordered_fit.rms = 0.02;
  RheologyFile g = parse_rheology(rheology_to_json(f), "round-trip");
  EXPECT_EQ(g.rheology.disordered.mu_m, 0.73);
  EXPECT_EQ(g.rheology.ordered.phi_max, 0.67);
  EXPECT_EQ(g.disordered_fit.standard_error.at("mu_s"), 0.01);
  EXPECT_EQ(*g.disordered_fit.n_points, 120);
  EXPECT_EQ(*g.disordered_fit.rms, 0.02);
  EXPECT_FALSE(g.ordered_fit.n_points.has_value());
}

TEST(RheologyFile, FitSummaryRoundTripsWithUnavailableCorrelations) {
  RheologyFile f = read_rheology_file(kTable1);
  f.ordered_fit.rms_mu = 0.011;
  f.ordered_fit.rms_phi = 0.004;
  f.ordered_fit.correlation_parameters = {"mu_s", "mu_m"};
  f.ordered_fit.correlation = {{1.0, std::nan("")}, {std::nan(""), 1.0}};  // mu_m on its bound
  f.ordered_fit.at_bound = {"mu_m"};
  f.ordered_fit.shared = {"I0", "b"};
  const std::string json = rheology_to_json(f);
  EXPECT_THAT(json, HasSubstr("null"));
  RheologyFile g = parse_rheology(json, "round-trip");
  EXPECT_EQ(*g.ordered_fit.rms_mu, 0.011);
  EXPECT_EQ(*g.ordered_fit.rms_phi, 0.004);
  ASSERT_EQ(g.ordered_fit.correlation.size(), 2u);
  EXPECT_EQ(g.ordered_fit.correlation[0][0], 1.0);
  EXPECT_TRUE(std::isnan(g.ordered_fit.correlation[0][1]));
  EXPECT_EQ(g.ordered_fit.at_bound, std::vector<std::string>{"mu_m"});
  EXPECT_EQ(g.ordered_fit.shared, (std::vector<std::string>{"I0", "b"}));
  EXPECT_TRUE(g.disordered_fit.correlation.empty());
}

TEST(RheologyFile, BadInputIsNamed) {
  const std::string ok_ord = R"("ordered": {"q6": 0.94, "mu_s": 0.33, "mu_m": 0.56, "I0": 0.38, "phi_max": 0.67, "a": 0.08, "b": 1.18})";
  EXPECT_EQ(parse_error("{" + ok_ord + "}"), "r.json: missing object \"disordered\"");
  EXPECT_EQ(parse_error(R"({"disordered": {"q6": 0.08, "mu_m": 0.73, "I0": 0.38, "phi_max": 0.59, "a": 0.18, "b": 1.18}, )" + ok_ord + "}"),
            "r.json: disordered.mu_s is missing");
  EXPECT_EQ(parse_error(R"({"disordered": {"q6": 0.08, "mu_s": "x", "mu_m": 0.73, "I0": 0.38, "phi_max": 0.59, "a": 0.18, "b": 1.18}, )" + ok_ord + "}"),
            "r.json: disordered.mu_s must be a number");
  EXPECT_EQ(parse_error(R"({"disordered": {"q6": 0.08, "mu_s": 0.8, "mu_m": 0.73, "I0": 0.38, "phi_max": 0.59, "a": 0.18, "b": 1.18}, )" + ok_ord + "}"),
            "r.json: disordered: needs 0 < mu_s < mu_m");
  EXPECT_EQ(parse_error(R"({"disordered": {"q6": 0.98, "mu_s": 0.38, "mu_m": 0.73, "I0": 0.38, "phi_max": 0.59, "a": 0.18, "b": 1.18}, )" + ok_ord + "}"),
            "r.json: ordered.q6 must be larger than disordered.q6 for the linear_q6 interpolation");
  EXPECT_THAT(parse_error("{not json"), HasSubstr("r.json: not valid JSON"));
  EXPECT_EQ(parse_error("[1]"), "r.json: a rheology file must be a JSON object");
}

// The order closure section: written and read back with its fit summary; a file without it has
// none; values outside their ranges are named.
TEST(RheologyFile, OrderClosureRoundTripsAndIsOptional) {
  RheologyFile file = read_rheology_file(kTable1);
  EXPECT_FALSE(file.order_closure.has_value()) << "older files have no closure and stay valid";
  file.order_closure = OrderClosure{0.03, 0.97, 0.85, 12.5};
  file.order_closure_fit.standard_error.fill(std::nan(""));
  file.order_closure_fit.standard_error[1] = 0.01, file.order_closure_fit.standard_error[2] = 0.05;
  file.order_closure_fit.standard_error[3] = 2.0;
  for (auto& row : file.order_closure_fit.covariance) row.fill(0.0);
  file.order_closure_fit.covariance[1][1] = 1e-4;
  file.order_closure_fit.covariance[0][0] = std::nan("");
  file.order_closure_fit.n_points = 880;
  file.order_closure_fit.rms = 0.137;
  file.order_closure_fit.scenes = {"a", "b"};
  const RheologyFile back = parse_rheology(rheology_to_json(file), "r.json");
  ASSERT_TRUE(back.order_closure.has_value());
  EXPECT_DOUBLE_EQ(back.order_closure->q_wall, 0.97);
  EXPECT_DOUBLE_EQ(back.order_closure->length_per_wall_friction, 12.5);
  EXPECT_DOUBLE_EQ(back.order_closure->length(0.1), 0.85 + 1.25);
  EXPECT_TRUE(std::isnan(back.order_closure_fit.standard_error[0]));
  EXPECT_DOUBLE_EQ(back.order_closure_fit.standard_error[3], 2.0);
  EXPECT_DOUBLE_EQ(back.order_closure_fit.covariance[1][1], 1e-4);
  EXPECT_TRUE(std::isnan(back.order_closure_fit.covariance[0][0]));
  EXPECT_EQ(back.order_closure_fit.n_points, 880);
  EXPECT_EQ(back.order_closure_fit.scenes, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(back.order_closure->form, OrderClosureForm::wall_nucleation);
  EXPECT_THAT(rheology_to_json(file), Not(HasSubstr("q_ordered"))) << "the wall form writes its four parameters";

  // The stress_ratio form: seven parameters and a 7 × 7 covariance.
  file.order_closure->form = OrderClosureForm::stress_ratio;
  file.order_closure->q_ordered = 0.6, file.order_closure->stress_ratio_threshold = 0.47;
  file.order_closure->stress_ratio_width = 0.02;
  file.order_closure_fit.standard_error[6] = 0.004;
  file.order_closure_fit.covariance[6][5] = 3e-5;
  const RheologyFile stress = parse_rheology(rheology_to_json(file), "r.json");
  ASSERT_TRUE(stress.order_closure.has_value());
  EXPECT_EQ(stress.order_closure->form, OrderClosureForm::stress_ratio);
  EXPECT_DOUBLE_EQ(stress.order_closure->q_ordered, 0.6);
  EXPECT_DOUBLE_EQ(stress.order_closure->stress_ratio_threshold, 0.47);
  EXPECT_DOUBLE_EQ(stress.order_closure->stress_ratio_width, 0.02);
  EXPECT_DOUBLE_EQ(stress.order_closure_fit.standard_error[6], 0.004);
  EXPECT_DOUBLE_EQ(stress.order_closure_fit.covariance[6][5], 3e-5);
  EXPECT_NEAR(stress.order_closure->ordered_share(0.47), 0.5, 1e-15);
}

TEST(RheologyFile, BadOrderClosureIsNamed) {
  std::string text = rheology_to_json(read_rheology_file(kTable1));
  auto with = [&](const std::string& closure) {
    std::string t = text;
    t.insert(t.rfind('}'), ", \"order_closure\": " + closure);
    return parse_error(t);
  };
  const std::string ok = R"("q_disordered": 0.03, "q_wall": 0.97, "length_0": 0.85, "length_per_wall_friction": 12.5)";
  EXPECT_EQ(with("{" + std::string(R"("q_disordered": 0.03, "q_wall": 0.97, "length_0": 0.85)") + "}"),
            "r.json: order_closure.length_per_wall_friction is missing");
  EXPECT_EQ(with(R"({"q_disordered": 0.03, "q_wall": 1.5, "length_0": 0.85, "length_per_wall_friction": 12.5})"),
            "r.json: order_closure.q_wall must be in [0, 1]");
  EXPECT_EQ(with(R"({"q_disordered": 0.03, "q_wall": 0.97, "length_0": 0, "length_per_wall_friction": 12.5})"),
            "r.json: order_closure.length_0 must be positive");
  EXPECT_EQ(with(R"({"q_disordered": 0.03, "q_wall": 0.97, "length_0": 0.85, "length_per_wall_friction": -1})"),
            "r.json: order_closure.length_per_wall_friction must be non-negative");
  EXPECT_EQ(with(R"({"form": "tanh", )" + ok + "}"),
            "r.json: order_closure.form \"tanh\" is not supported (\"wall_nucleation\" or \"stress_ratio\")");
  EXPECT_EQ(with(R"({"form": "stress_ratio", )" + ok + "}"), "r.json: order_closure.q_ordered is missing");
  const std::string stress = ok + R"(, "q_ordered": 0.6, "stress_ratio_threshold": 0.47)";
  EXPECT_EQ(with(R"({"form": "stress_ratio", )" + stress + R"(, "stress_ratio_width": 0})"),
            "r.json: order_closure.stress_ratio_width must be positive");
  EXPECT_EQ(with(R"({"form": "stress_ratio", )" + stress + R"(, "stress_ratio_width": 0.02, "covariance": [[1]]})"),
            "r.json: order_closure.covariance must be a 7 × 7 array");
  EXPECT_EQ(with(R"({"q_disordered": "x", "q_wall": 0.97, "length_0": 0.85, "length_per_wall_friction": 12.5})"),
            "r.json: order_closure.q_disordered must be a number");
  EXPECT_EQ(with("{" + ok + R"(, "covariance": [[1, 2]]})"), "r.json: order_closure.covariance must be a 4 × 4 array");
  EXPECT_EQ(with("5"), "r.json: order_closure must be an object");
  EXPECT_EQ(parse_error(text), "no error") << "the file without the section parses";
}

// The nonlocal section: written and read back; a file without it has none; bad values named; the
// scene's own A wins over the file's, the file's over none.
TEST(RheologyFile, NonlocalAmplitudeRoundTripsAndIsTheDefaultOfAScene) {
  RheologyFile file = read_rheology_file(kTable1);
  EXPECT_FALSE(file.nonlocal_amplitude.has_value()) << "older files have no amplitude and stay valid";
  const io::Scene bare = io::parse_scene("[channel]\nwall_friction = 0.1\n", "s.toml");
  EXPECT_FALSE(continuum_scene(file, bare).continuum.nonlocal_amplitude.has_value());
  NonlocalAmplitude a;
  a.value = 0.65;
  a.standard_error = 0.02;
  a.n_points = 64;
  a.effective_points = 13.2;
  a.rms_log_velocity = 0.28;
  a.scenes = {"tail"};
  file.nonlocal_amplitude = a;
  const RheologyFile back = parse_rheology(rheology_to_json(file), "r.json");
  ASSERT_TRUE(back.nonlocal_amplitude.has_value());
  EXPECT_DOUBLE_EQ(back.nonlocal_amplitude->value, 0.65);
  EXPECT_DOUBLE_EQ(back.nonlocal_amplitude->standard_error, 0.02);
  EXPECT_EQ(back.nonlocal_amplitude->n_points, 64);
  EXPECT_DOUBLE_EQ(back.nonlocal_amplitude->effective_points, 13.2);
  EXPECT_EQ(back.nonlocal_amplitude->scenes, (std::vector<std::string>{"tail"}));
  EXPECT_EQ(continuum_scene(back, bare).continuum.nonlocal_amplitude, 0.65);
  const io::Scene own = io::parse_scene("[continuum]\nnonlocal_amplitude = 0.3\n", "s.toml");
  EXPECT_EQ(continuum_scene(back, own).continuum.nonlocal_amplitude, 0.3);

  std::string text = rheology_to_json(read_rheology_file(kTable1));
  auto with = [&](const std::string& section) {
    std::string t = text;
    t.insert(t.rfind('}'), ", \"nonlocal\": " + section);
    return parse_error(t);
  };
  EXPECT_EQ(with("{}"), "r.json: nonlocal.amplitude is missing");
  EXPECT_EQ(with(R"({"amplitude": 0})"), "r.json: nonlocal.amplitude must be in (0, 10]");
  EXPECT_EQ(with(R"({"amplitude": "x"})"), "r.json: nonlocal.amplitude must be a number");
  EXPECT_EQ(with("[1]"), "r.json: nonlocal must be an object");
  EXPECT_EQ(with(R"({"amplitude": 0.5, "stderr": null})"), "no error");
  EXPECT_EQ(with(R"({"amplitude": 0.5, "form": "quick"})"),
            "r.json: nonlocal.form 'quick' is not one of steady, dynamic");
}

// An A per state: both amplitudes, their errors and correlation round-trip; a scene takes both
// from the file, or both from itself (its A alone is uniform); a bad ordered A is named.
TEST(RheologyFile, AmplitudePerStateRoundTripsAndASceneTakesBothOrNeither) {
  RheologyFile file = read_rheology_file(kTable1);
  NonlocalAmplitude a;
  a.value = 0.6;
  a.ordered = 0.25;
  a.standard_error = 0.05;
  a.ordered_standard_error = 0.03;
  a.correlation = -0.4;
  file.nonlocal_amplitude = a;
  const RheologyFile back = parse_rheology(rheology_to_json(file), "r.json");
  ASSERT_TRUE(back.nonlocal_amplitude && back.nonlocal_amplitude->ordered);
  EXPECT_DOUBLE_EQ(*back.nonlocal_amplitude->ordered, 0.25);
  EXPECT_DOUBLE_EQ(back.nonlocal_amplitude->ordered_standard_error, 0.03);
  EXPECT_DOUBLE_EQ(back.nonlocal_amplitude->correlation, -0.4);
  const io::Scene bare = io::parse_scene("[channel]\nwall_friction = 0.1\n", "s.toml");
  const io::ContinuumSpec from_file = continuum_scene(back, bare).continuum;
  EXPECT_EQ(from_file.nonlocal_amplitude, 0.6);
  EXPECT_EQ(from_file.nonlocal_amplitude_ordered, 0.25);
  const io::ContinuumSpec own =
      continuum_scene(back, io::parse_scene("[continuum]\nnonlocal_amplitude = 0.3\n", "s.toml")).continuum;
  EXPECT_EQ(own.nonlocal_amplitude, 0.3);
  EXPECT_FALSE(own.nonlocal_amplitude_ordered.has_value()) << "the scene's A is uniform";
  std::string text = rheology_to_json(read_rheology_file(kTable1));
  text.insert(text.rfind('}'), R"(, "nonlocal": {"amplitude": 0.5, "ordered_amplitude": 11})");
  EXPECT_EQ(parse_error(text), "r.json: nonlocal.ordered_amplitude must be in (0, 10]");
  text = rheology_to_json(read_rheology_file(kTable1));
  text.insert(text.rfind('}'), R"(, "nonlocal": {"amplitude": 0.5, "ordered_amplitude": 0.3, "correlation": 1.5})");
  EXPECT_EQ(parse_error(text), "r.json: nonlocal.correlation must be in [-1, 1]");
  text = rheology_to_json(read_rheology_file(kTable1));
  text.insert(text.rfind('}'),
              R"(, "nonlocal": {"amplitude": 0.5, "ordered_amplitude": 0.3, "ordered_stderr": null, "correlation": null})");
  EXPECT_EQ(parse_error(text), "no error") << "unknown errors are null";
}

// The file's A belongs to the fluidity equation it was fitted with: a nonlocal scene that asks
// for another form or base and sets no A of its own is refused, naming both and the way out.
TEST(RheologyFile, NonlocalAmplitudeOfAnotherFormIsRefused) {
  RheologyFile file = read_rheology_file(kTable1);
  NonlocalAmplitude a;
  a.value = 0.65;
  a.form = io::NonlocalForm::dynamic;
  a.base = io::FluidityBase::no_fluidity;
  file.nonlocal_amplitude = a;
  const RheologyFile back = parse_rheology(rheology_to_json(file), "r.json");
  ASSERT_TRUE(back.nonlocal_amplitude.has_value());
  EXPECT_EQ(back.nonlocal_amplitude->form, io::NonlocalForm::dynamic);
  EXPECT_EQ(back.nonlocal_amplitude->base, io::FluidityBase::no_fluidity);
  const io::Scene steady = io::parse_scene("[continuum]\nrheology = \"nonlocal\"\n", "s.toml");
  try {
    continuum_scene(back, steady);
    ADD_FAILURE() << "a steady-form scene took a dynamic-form A";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("r.json: nonlocal.amplitude was fitted with nonlocal_form = dynamic, "
                                    "fluidity_base = no_fluidity; s.toml asks for steady, zero_flux"));
    EXPECT_THAT(e.what(), HasSubstr("--nonlocal-form steady --fluidity-base zero_flux"));
  }
  const io::Scene dynamic = io::parse_scene(
      "[continuum]\nrheology = \"nonlocal\"\nnonlocal_form = \"dynamic\"\nfluidity_base = \"no_fluidity\"\n", "s.toml");
  EXPECT_EQ(continuum_scene(back, dynamic).continuum.nonlocal_amplitude, 0.65);
  const io::Scene local = io::parse_scene("", "s.toml");
  EXPECT_EQ(continuum_scene(back, local).continuum.nonlocal_amplitude, 0.65) << "a local scene is not refused";
}

}  // namespace
}  // namespace granflow::fitting
