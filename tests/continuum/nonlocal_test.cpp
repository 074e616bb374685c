// The nonlocal fluidity option (continuum/nonlocal_fluidity.hpp): the 1D layer, where the stress
// ratio is tan β everywhere and the fixed point settles at once; the limit A → 0 returning the
// local flow; the amplitude sweep returning what predict() returns; and the creeping bed of the
// shipped μpw = 0.1 and 0.15 runs, whose fixed-bed height the local model overestimates by
// 0.8–2.5 d, against the DEM — with A = 0.48 (the glass-bead value of Henann & Kamrin) and with the
// shipped file's A, fitted to the μpw = 0.15 tail (its held-out counterpart:
// tests/pipeline/leave_one_scene_out_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "continuum_scenes.hpp"
#include "granflow/continuum/nonlocal_fluidity.hpp"
#include "granflow/continuum/validation.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::continuum {
namespace {

io::Scene layer(io::RheologyModel model, double amplitude, int ny = 40) {
  io::Scene s = testing::channel_scene(30.0, 28.0, "frictionless", 0.0, ny, 1);
  s.continuum.rheology = model;
  s.continuum.nonlocal_amplitude = amplitude;
  return s;
}

// |Q_nonlocal − Q_local| / Q_local on the same grid.
double departure(double amplitude, int ny) {
  const fitting::Rheology r = testing::table_one();
  const Q6Source q6 = uniform_q6(r.disordered.q6);
  const double local = predict(layer(io::RheologyModel::local, amplitude, ny), r, q6).flow_rate;
  return std::abs(predict(layer(io::RheologyModel::nonlocal, amplitude, ny), r, q6).flow_rate - local) / local;
}

TEST(Nonlocal, OneDimensionalLayerSettlesAtOnce) {
  const fitting::Rheology r = testing::table_one();
  const Prediction p = predict(layer(io::RheologyModel::nonlocal, 0.48), r, uniform_q6(r.disordered.q6));
  // μ = tan β at every depth (statics): g depends on the flow only through P, one more pass
  EXPECT_LE(p.nonlocal_iterations, 3);
  EXPECT_EQ(p.field.notes.at("rheology"), "nonlocal");
  EXPECT_GT(p.field.map("fluidity").minCoeff(), 0.0);
}

// The 1D layer's semi-analytic fluidity. With μ = tan β at every depth, I and so φ are uniform,
// P = ρp φ g cos β (H − y), and the problem is linear with constant ξ:
//   g − ξ² g'' = g_loc(y) = C √(H − y),  g'(0) = g'(H) = 0,
//   g(y) = ∫₀ᴴ G(y, s) g_loc(s) ds,  G = cosh(y_</ξ) cosh((H − y_>)/ξ) / (ξ sinh(H/ξ)),
// the integral by the midpoint rule on 2·10⁵ points (its error, ~10⁻⁷, far below the grid's).
// The error relative to max g, in the interior (more than 10 d, 8 ξ, below the surface) and
// overall: g_loc ∝ √(H − y) has an unbounded slope at the surface, where the cell-centred source
// is first order in its cell, so the top cells converge more slowly than the interior's second
// order, and their error reaches a few ξ down (measured: interior 1.2e-4 then 3.0e-5, order 2.0;
// overall 3.3e-3 then 1.4e-3, order 1.3).
struct FluidityError {
  double interior = 0.0, overall = 0.0;
};
FluidityError fluidity_error(int ny) {
  const fitting::Rheology r = testing::table_one();
  const Prediction p = predict(layer(io::RheologyModel::nonlocal, 0.48, ny), r, uniform_q6(r.disordered.q6));
  const double H = p.height, beta = 28.0 * M_PI / 180.0, mu = std::tan(beta);
  const fitting::RheologyParameters& law = r.disordered;
  const double I = law.I0 * (mu - law.mu_s) / (law.mu_m - mu);
  const double phi = p.field.map("phi")(0, 0);
  const double C = std::sqrt(phi * std::cos(beta)) * I / mu;  // √(P/ρp)/d · I/μ = C √(H − y), d = g = 1
  const double xi = 0.48 / std::sqrt(mu - law.mu_s);
  const int n = 200000;
  FluidityError e;
  double largest = 0.0;
  for (Eigen::Index j = 0; j < p.field.y.size(); ++j) {
    const double y = p.field.y[j];
    double g = 0.0;
    for (int q = 0; q < n; ++q) {
      const double s = (q + 0.5) * H / n;
      const double G = std::cosh(std::min(y, s) / xi) * std::cosh((H - std::max(y, s)) / xi) / (xi * std::sinh(H / xi));
      g += G * C * std::sqrt(H - s) * H / n;
    }
    const double error = std::abs(p.field.map("fluidity")(j, 0) - g);
    e.overall = std::max(e.overall, error);
    if (y < H - 10.0) e.interior = std::max(e.interior, error);
    largest = std::max(largest, g);
  }
  e.interior /= largest;
  e.overall /= largest;
  return e;
}

TEST(Nonlocal, OneDimensionalLayerConvergesToItsSemiAnalyticFluidity) {
  const FluidityError coarse = fluidity_error(40), fine = fluidity_error(80);
  std::printf("interior %.3g then %.3g; overall %.3g then %.3g\n", coarse.interior, fine.interior, coarse.overall,
              fine.overall);
  EXPECT_LT(fine.interior, 1e-4);
  EXPECT_GT(coarse.interior / fine.interior, 3.5) << "second order in the interior";
  EXPECT_LT(fine.overall, 2e-3);
  EXPECT_GT(coarse.overall / fine.overall, 2.2) << "order above 1 at the surface";
}

// The dynamic form's stopping height (nonlocal_fluidity.hpp): a layer at tan β with g = 0 at the
// base rests below h_stop = (π/2) A d/√(tan β − μs) and flows above it, at two inclinations (the
// curve's shape, h_stop ∝ 1/√(tan β − μs); 20 % either side, where the iteration contracts
// within its 200 passes, the grid's error in k₁ being O(Δy²) ≈ 10⁻⁴). With the default zero-flux
// base the same layers flow at any height: the steady form has no stopping height.
TEST(Nonlocal, DynamicFormRestsBelowTheStoppingHeight) {
  const fitting::Rheology r = testing::table_one();
  const Q6Source q6 = uniform_q6(r.disordered.q6);
  for (const double beta : {26.0, 30.0}) {
    const double h_stop = 0.5 * M_PI * 0.48 / std::sqrt(std::tan(beta * M_PI / 180.0) - r.disordered.mu_s);
    for (const double factor : {0.8, 1.25}) {
      io::Scene s = testing::channel_scene(factor * h_stop, beta, "frictionless", 0.0, 40, 1);
      s.continuum.rheology = io::RheologyModel::nonlocal;
      s.continuum.nonlocal_amplitude = 0.48;
      s.continuum.nonlocal_form = io::NonlocalForm::dynamic;
      s.continuum.fluidity_base = io::FluidityBase::no_fluidity;
      const Prediction p = predict(s, r, q6);
      const std::string at = "β = " + std::to_string(beta) + "°, H = " + std::to_string(factor) + " h_stop";
      if (factor < 1.0) {
        EXPECT_EQ(p.outcome, Outcome::static_bed) << at;
        EXPECT_EQ(p.flow_rate, 0.0) << at;
      } else {
        EXPECT_EQ(p.outcome, Outcome::flowing) << at;
        EXPECT_GT(p.flow_rate, 0.0) << at;
      }
      s.continuum.fluidity_base = io::FluidityBase::zero_flux;
      s.continuum.nonlocal_form = io::NonlocalForm::steady;
      EXPECT_GT(predict(s, r, q6).flow_rate, 0.0) << at << ", steady form, zero-flux base";
    }
  }
}

// As A → 0 the field returns g_loc (ξ = A d/√|μ − μs| → 0) and the flow rule with Δ = 0 is the
// local law evaluated by the same call (nonlocal_flow_rule.hpp), so the local steady state is the
// fixed point: at A = 0 the nonlocal prediction is the local one bit for bit, on the 1D layer and
// on a 2D section with Coulomb walls and a q6 that varies (faces and cells with different laws).
// Above it the departure is the fluidity's spreading, ξ²∇²g_loc, second order in A and not the
// grid's: measured on the 1D layer 1.6e-6, 6.5e-6, 2.6e-5 at A = 0.01, 0.02, 0.04, the same on 40
// and 80 cells. At A = 0.48, ξ ≈ 1.1 d spreads the fluidity over the 30 d layer: a departure
// below 2 %.
TEST(Nonlocal, AmplitudeZeroIsTheLocalFlowBitForBit) {
  const fitting::Rheology r = testing::table_one();
  const Q6Source q6 = uniform_q6(r.disordered.q6);
  EXPECT_EQ(departure(0.0, 40), 0.0);
  io::Scene section = testing::channel_scene(12.0, 26.0, "coulomb", 0.3, 16, 12);
  io::SectionMap order(16, 12);
  for (int j = 0; j < 16; ++j)
    for (int k = 0; k < 12; ++k) order(j, k) = 0.5 + 0.4 * std::sin(0.7 * j + 1.3 * k);
  const double w = section.channel.width;
  const Q6Source varying =
      q6_from_map(Eigen::VectorXd::LinSpaced(16, 0.0, 12.0), Eigen::VectorXd::LinSpaced(12, -0.5 * w, 0.5 * w), order,
                  "a q6 between 0.1 and 0.9");
  const Prediction local = predict(section, r, varying);
  section.continuum.rheology = io::RheologyModel::nonlocal;
  section.continuum.nonlocal_amplitude = 0.0;
  const Prediction nonlocal = predict(section, r, varying);
  EXPECT_EQ(nonlocal.flow_rate, local.flow_rate);
  EXPECT_EQ(nonlocal.field.map("vx"), local.field.map("vx"));
  EXPECT_EQ(nonlocal.nonlocal_iterations, 1);
}

TEST(Nonlocal, DepartureFromTheLocalFlowIsSecondOrderInTheAmplitude) {
  const double a1 = departure(0.01, 40), a2 = departure(0.02, 40), a4 = departure(0.04, 40);
  std::printf("departure %.3g, %.3g, %.3g at A = 0.01, 0.02, 0.04\n", a1, a2, a4);
  EXPECT_NEAR(a2 / a1, 4.0, 0.4);
  EXPECT_NEAR(a4 / a2, 4.0, 0.4);
  EXPECT_NEAR(departure(0.02, 80) / a2, 1.0, 0.1) << "the amplitude's, not the grid's";
  const double wide = departure(0.48, 80);
  EXPECT_GT(wide, 100.0 * a2);
  EXPECT_LT(wide, 0.02);
}

// The sweep's local steady state is predict()'s, and its relaxation the same computation.
TEST(Nonlocal, AmplitudeSweepIsThePredictionAtEachAmplitude) {
  const fitting::Rheology r = testing::table_one();
  const Q6Source q6 = uniform_q6(r.disordered.q6);
  const NonlocalPredictions sweep(layer(io::RheologyModel::local, 0.48), r, q6);
  for (double A : {0.3, 0.9}) {
    const Prediction direct = predict(layer(io::RheologyModel::nonlocal, A), r, q6);
    const Prediction swept = sweep.at(A);
    EXPECT_EQ(swept.flow_rate, direct.flow_rate) << "A = " << A;
    EXPECT_EQ(swept.nonlocal_amplitude, A);
    EXPECT_EQ(swept.field.map("fluidity"), direct.field.map("fluidity"));
  }
}

// A per state (fitting/nonlocal_amplitude.hpp): A(q6) = (1 − w) A_d + w A_o with the rheology's
// weight w held to [0, 1].
TEST(NonlocalModel, AmplitudeIsInterpolatedInTheOrderAndHeldBetweenTheStates) {
  fitting::Rheology r = testing::table_one();
  r.disordered.q6 = 0.1, r.ordered.q6 = 0.9;
  NonlocalModel m{0.6, 0.2, &r, io::NonlocalForm::steady, io::FluidityBase::zero_flux};
  EXPECT_EQ(m.amplitude_at(0.1), 0.6);
  EXPECT_EQ(m.amplitude_at(0.9), 0.2);
  EXPECT_NEAR(m.amplitude_at(0.5), 0.4, 1e-15);
  EXPECT_EQ(m.amplitude_at(0.0), 0.6) << "below the disordered state's q6";
  EXPECT_EQ(m.amplitude_at(1.0), 0.2) << "above the ordered state's q6";
  EXPECT_FALSE(m.is_local());
  m.ordered_amplitude.reset();
  EXPECT_EQ(m.amplitude_at(0.9), 0.6) << "without A_o, A is uniform";
}

// On a section whose q6 varies between the states, equal amplitudes are the uniform A bit for bit;
// a map at one state's q6 is that state's A everywhere, the other state's A unused.
TEST(Nonlocal, AmplitudePerStateIsEachStatesAmplitudeWhereTheOrderIsPure) {
  const fitting::Rheology r = testing::table_one();
  io::Scene section = testing::channel_scene(12.0, 26.0, "coulomb", 0.3, 16, 12);
  section.continuum.rheology = io::RheologyModel::nonlocal;
  io::SectionMap order(16, 12);
  for (int j = 0; j < 16; ++j)
    for (int k = 0; k < 12; ++k) order(j, k) = 0.5 + 0.4 * std::sin(0.7 * j + 1.3 * k);
  const double w = section.channel.width;
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(16, 0.0, 12.0), z = Eigen::VectorXd::LinSpaced(12, -0.5 * w, 0.5 * w);
  auto at = [&](const Q6Source& q6, double A, std::optional<double> A_o) {
    io::Scene s = section;
    s.continuum.nonlocal_amplitude = A;
    s.continuum.nonlocal_amplitude_ordered = A_o;
    return predict(s, r, q6);
  };
  const Q6Source varying = q6_from_map(y, z, order, "a q6 between 0.1 and 0.9");
  const Prediction uniform = at(varying, 0.5, std::nullopt), equal = at(varying, 0.5, 0.5);
  EXPECT_EQ(equal.field.map("vx"), uniform.field.map("vx"));
  EXPECT_EQ(equal.nonlocal_amplitude_ordered, 0.5);
  EXPECT_TRUE(std::isnan(uniform.nonlocal_amplitude_ordered));
  const Prediction mixed = at(varying, 0.5, 0.2);
  EXPECT_NE(mixed.flow_rate, uniform.flow_rate) << "the ordered cells take another A";
  for (const auto& [q6, A] : {std::pair{r.disordered.q6, 0.5}, std::pair{r.ordered.q6, 0.2}}) {
    const Q6Source pure = uniform_q6(q6);
    EXPECT_EQ(at(pure, 0.5, 0.2).field.map("vx"), at(pure, A, std::nullopt).field.map("vx")) << "q6 = " << q6;
  }
  // the same in the dynamic form and with the coupled Newton solver, where A enters per cell too
  section.continuum.nonlocal_form = io::NonlocalForm::dynamic;
  const Q6Source ordered = uniform_q6(r.ordered.q6);
  EXPECT_EQ(at(ordered, 0.5, 0.2).field.map("vx"), at(ordered, 0.2, std::nullopt).field.map("vx")) << "dynamic";
  // (the Newton solver on the 1D layer, where it converges: nonlocal_newton.hpp)
  section = layer(io::RheologyModel::nonlocal, 0.5);
  section.continuum.nonlocal_solver = io::NonlocalSolver::newton;
  EXPECT_EQ(at(ordered, 0.5, 0.2).field.map("vx"), at(ordered, 0.2, std::nullopt).field.map("vx")) << "Newton";
}

// The shipped runs with a fixed bed, each with its own scene and q6 map and the shipped fit; A the
// given one, else the file's.
const fitting::RheologyFile& shipped_fit() {
  static const fitting::RheologyFile f =
      fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/fitted_continuum.json");
  return f;
}

ValidationReport bed_of(const std::string& profile, io::RheologyModel model, std::optional<double> amplitude = {}) {
  const io::Profiles p = io::read_profiles(GRANFLOW_SOURCE_DATA "/profiles/" + profile);
  io::Scene particle_scene = p.scene;
  particle_scene.continuum.rheology = model;
  particle_scene.continuum.nonlocal_amplitude = amplitude;
  const io::Scene s = fitting::continuum_scene(shipped_fit(), particle_scene);
  return compare_with_dem(p, predict(s, shipped_fit().rheology, q6_from_profile_map(p)).field);
}

// Creep lowers the fixed bed below the local one in both scenes with a creeping bed. At μpw = 0.15
// the glass beads' A puts it within 1 d of the DEM's (the target; measured 0.7 d, the local model
// 1.4 d). At the ordered μpw = 0.1 the local model already puts the bed within 0.4 d, and the
// glass beads' creep lowers it by 1.6 d too far: its bed asks for the smaller A of the steady beds
// (docs/findings.md, "The creeping bed and the nonlocal amplitude").
TEST(Nonlocal, CreepLowersTheFixedBedToTheDemsWithTheGlassBeadAmplitude) {
  struct Case {
    const char* profile;
    bool within_one_d;
  };
  for (const Case c : {Case{"paper_b28_n4500_l10_mupw0.15.h5", true}, Case{"validation/paper_b28_n4500_l10_mupw0.1.h5", false}}) {
    const ValidationReport local = bed_of(c.profile, io::RheologyModel::local);
    const ValidationReport nonlocal = bed_of(c.profile, io::RheologyModel::nonlocal, fitting::kGlassBeadAmplitude);
    EXPECT_LT(nonlocal.fixed_bed_continuum, local.fixed_bed_continuum) << c.profile << ": creep below the local bed";
    if (!c.within_one_d) continue;
    EXPECT_LT(std::abs(nonlocal.fixed_bed_continuum - nonlocal.fixed_bed_dem), 1.0) << c.profile;
    EXPECT_LT(std::abs(nonlocal.fixed_bed_continuum - nonlocal.fixed_bed_dem),
              std::abs(local.fixed_bed_continuum - local.fixed_bed_dem))
        << c.profile;
  }
}

// In-sample: the shipped A is fitted to this tail, the μpw = 0.15 flow's latest steady state, so
// this checks the fit, not a prediction (the held-out beds: tests/pipeline/leave_one_scene_out_test.cpp).
// The targets — bed within 1 d, the tail within a factor of 2 over 6 d below the bed top — hold
// here (measured 0.88 d; tail ratios 1.65, 1.32, 0.52).
TEST(Nonlocal, FittedAmplitudeReproducesTheTailItWasFittedTo) {
  ASSERT_TRUE(shipped_fit().nonlocal_amplitude.has_value());
  const ValidationReport r = bed_of("later/paper_b28_n4500_l10_mupw0.15_sets21-25.h5", io::RheologyModel::nonlocal);
  EXPECT_LT(std::abs(r.fixed_bed_continuum - r.fixed_bed_dem), 1.0);
  for (std::size_t t = 0; t < kTailDepths.size(); ++t) {
    ASSERT_TRUE(std::isfinite(r.tail_dem[t])) << kTailDepths[t] << " d";
    const double ratio = r.tail_continuum[t] / r.tail_dem[t];
    EXPECT_GT(ratio, 0.5) << kTailDepths[t] << " d below the bed";
    EXPECT_LT(ratio, 2.0) << kTailDepths[t] << " d below the bed";
  }
}

// The coupled Newton system (nonlocal_newton.hpp) and the fixed point solve the same discrete
// equations: on the 1D layer, and on the shipped μpw = 1e-4 plug (2D, Coulomb walls, its own q6
// map and the shipped fit), they agree to the tolerance (flow rates to 1e-6 relative, g to 1e-6 of
// its maximum). On a section with a creeping bed Newton does not converge from the local state:
// the flow rule μ = I/D below yield is steep where I and Δ both vanish, in the deep bed.
TEST(Nonlocal, NewtonSystemAgreesWithTheFixedPoint) {
  struct Case {
    io::Scene scene;
    fitting::Rheology rheology;
    Q6Source q6;
  };
  const fitting::Rheology r = testing::table_one();
  const std::string plug = "paper_b28_n4500_l10_mupw0.0001";
  io::Scene shipped = io::read_scene_file(GRANFLOW_SOURCE_DATA "/scenes/" + plug + ".toml");
  shipped.continuum.rheology = io::RheologyModel::nonlocal;
  for (Case c : {Case{layer(io::RheologyModel::nonlocal, 0.48), r, uniform_q6(r.disordered.q6)},
                 Case{fitting::continuum_scene(shipped_fit(), shipped), shipped_fit().rheology,
                      q6_from_profiles(GRANFLOW_SOURCE_DATA "/profiles/" + plug + ".h5")}}) {
    const Prediction fixed_point = predict(c.scene, c.rheology, c.q6);
    c.scene.continuum.nonlocal_solver = io::NonlocalSolver::newton;
    const Prediction newton = predict(c.scene, c.rheology, c.q6);
    const int nz = static_cast<int>(c.scene.continuum.nz);
    EXPECT_NEAR(newton.flow_rate, fixed_point.flow_rate, 1e-6 * fixed_point.flow_rate) << "nz = " << nz;
    const io::SectionMap& a = newton.field.map("fluidity");
    const io::SectionMap& b = fixed_point.field.map("fluidity");
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-6 * b.maxCoeff()) << "nz = " << nz;
    EXPECT_LT(newton.nonlocal_iterations, 10) << "Newton's own iterations, quadratic";
  }
}

}  // namespace
}  // namespace granflow::continuum
