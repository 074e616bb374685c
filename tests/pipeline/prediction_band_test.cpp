// The prediction band (pipeline/prediction_band.hpp) against the direct computation it stands
// for: with one uncertain parameter it is ½|Q(θ + σ) − Q(θ − σ)|, it grows in proportion to the
// standard errors where Q is smooth in them, it is zero without any, and the closure's parameters
// widen it only when the map is the closure's.
#include <gtest/gtest.h>

#include <cmath>

#include "granflow/fitting/rheology_file.hpp"
#include "granflow/pipeline/prediction_band.hpp"

namespace granflow::pipeline {
namespace {

const std::string kTable1 = GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json";

// A Coulomb-walled channel at μpw = 0.15 on a small grid, H from the particle count.
io::Scene scene() {
  return io::parse_scene("[channel]\nwall_friction = 0.15\n[particles]\ncount = 4500\n[continuum]\nny = 24\nnz = 8\n",
                         "band.toml");
}

fitting::RheologyFile with_wall_ratio(double standard_error) {
  fitting::RheologyFile f = fitting::read_rheology_file(kTable1);
  f.wall_friction_ratio = fitting::WallFrictionRatio{0.9, standard_error, 30, 0};
  return f;
}

continuum::Prediction solve(const io::Scene& s, const fitting::RheologyFile& f, const continuum::Q6Source& q6) {
  io::Scene continuum_scene = s;
  continuum_scene.channel.wall_friction = fitting::continuum_wall_friction(f, s.channel.wall_friction);
  return continuum::predict(continuum_scene, f.rheology, q6);
}

TEST(PredictionBand, OneParameterIsHalfTheSpreadOfTwoSolves) {
  const io::Scene s = scene();
  const continuum::Q6Source q6 = continuum::uniform_q6(0.3);
  const fitting::RheologyFile f = with_wall_ratio(0.04);
  const continuum::Prediction central = solve(s, f, q6);
  const PredictionBand band = prediction_band({s, &f, q6, false}, central);
  fitting::RheologyFile low = f, high = f;
  low.wall_friction_ratio->value -= 0.04;
  high.wall_friction_ratio->value += 0.04;
  const double direct = 0.5 * std::abs(solve(s, high, q6).flow_rate - solve(s, low, q6).flow_rate);
  EXPECT_EQ(band.parameters, 1);
  EXPECT_EQ(band.solves, 2);
  EXPECT_GT(direct, 0.0);
  EXPECT_NEAR(band.flow_rate_std, direct, 1e-9 * direct);
  EXPECT_TRUE(band.note.empty());
  // the vx map has a spread where the flow does
  EXPECT_GT(band.vx_std.maxCoeff(), 0.0);
}

// Under the lateral stress wall law the band moves K* (with linear_I: k0 and k1, each both states'
// line) and the sliding fraction f, not c_w: with only f uncertain it is ½|Q(f + σ) − Q(f − σ)|,
// and K*'s covariance adds its two axes.
TEST(PredictionBand, TheLateralStressLawMovesKAndTheSlidingFraction) {
  io::Scene s = scene();
  s.continuum.wall_law = io::WallLaw::lateral_stress;
  const continuum::Q6Source q6 = continuum::uniform_q6(0.3);
  fitting::RheologyFile f = with_wall_ratio(0.04);
  fitting::LateralStressRatio law;
  law.form = fitting::LateralStressForm::linear_I;
  law.k = {0.99, -0.67, 0.99, -0.67};
  law.I_min = 0.001, law.I_max = 0.8;
  f.rheology.lateral_stress_ratio = law;
  f.wall_sliding_fraction = fitting::WallFrictionRatio{0.97, 0.03, 30, 0};
  auto lateral_solve = [&](const fitting::RheologyFile& file) {
    return continuum::predict(fitting::continuum_scene(file, s), file.rheology, q6);
  };
  const continuum::Prediction central = lateral_solve(f);
  const PredictionBand only_f = prediction_band({s, &f, q6, false}, central);
  fitting::RheologyFile low = f, high = f;
  low.wall_sliding_fraction->value -= 0.03;
  high.wall_sliding_fraction->value += 0.03;
  const double direct = 0.5 * std::abs(lateral_solve(high).flow_rate - lateral_solve(low).flow_rate);
  EXPECT_EQ(only_f.parameters, 1);
  EXPECT_GT(direct, 0.0);
  EXPECT_NEAR(only_f.flow_rate_std, direct, 1e-6 * direct);
  f.rheology.lateral_stress_ratio->covariance << 4e-4, -1e-3, 4e-4, -1e-3, -1e-3, 3e-3, -1e-3, 3e-3, 4e-4, -1e-3, 4e-4,
      -1e-3, -1e-3, 3e-3, -1e-3, 3e-3;
  const PredictionBand with_k = prediction_band({s, &f, q6, false}, central);
  EXPECT_EQ(with_k.parameters, 3);
  EXPECT_GT(with_k.flow_rate_std, only_f.flow_rate_std);
}

TEST(PredictionBand, GrowsInProportionToTheStandardErrors) {
  const io::Scene s = scene();
  const continuum::Q6Source q6 = continuum::uniform_q6(0.3);
  const fitting::RheologyFile narrow = with_wall_ratio(0.01), wide = with_wall_ratio(0.02);
  const continuum::Prediction central = solve(s, narrow, q6);
  const double a = prediction_band({s, &narrow, q6, false}, central).flow_rate_std;
  const double b = prediction_band({s, &wide, q6, false}, central).flow_rate_std;
  // Q is smooth in c_w: the ratio is 2 up to the curvature over ±2 % of c_w
  EXPECT_NEAR(b / a, 2.0, 0.02);
}

// With the nonlocal rheology and an A per state from the file, A_o with a standard error (A_d
// without) is one parameter: the band is ½|Q(A_o + σ) − Q(A_o − σ)| on a partly ordered map; with
// A_d's error and their correlation too it is two parameters whose spreads combine by the
// covariance, so a positive correlation widens it and a negative one narrows it.
TEST(PredictionBand, AnAmplitudePerStateMovesTheOrderedAmplitude) {
  io::Scene s = scene();
  s.continuum.rheology = io::RheologyModel::nonlocal;
  const continuum::Q6Source q6 = continuum::uniform_q6(0.6);
  fitting::RheologyFile f = fitting::read_rheology_file(kTable1);
  fitting::NonlocalAmplitude a;
  a.value = 0.5;
  a.ordered = 0.3;
  a.ordered_standard_error = 0.03;
  f.nonlocal_amplitude = a;
  auto solve_nonlocal = [&](const fitting::RheologyFile& file) {
    return continuum::predict(fitting::continuum_scene(file, s), file.rheology, q6);
  };
  const continuum::Prediction central = solve_nonlocal(f);
  EXPECT_EQ(central.nonlocal_amplitude_ordered, 0.3);
  const PredictionBand band = prediction_band({s, &f, q6, false}, central);
  fitting::RheologyFile low = f, high = f;
  *low.nonlocal_amplitude->ordered -= 0.03;
  *high.nonlocal_amplitude->ordered += 0.03;
  const double direct = 0.5 * std::abs(solve_nonlocal(high).flow_rate - solve_nonlocal(low).flow_rate);
  EXPECT_EQ(band.parameters, 1);
  EXPECT_GT(direct, 0.0);
  EXPECT_NEAR(band.flow_rate_std, direct, 1e-9 * direct);

  f.nonlocal_amplitude->standard_error = 0.05;
  auto band_at = [&](double correlation) {
    f.nonlocal_amplitude->correlation = correlation;
    return prediction_band({s, &f, q6, false}, central);
  };
  const PredictionBand together = band_at(0.8), apart = band_at(-0.8);
  EXPECT_EQ(together.parameters, 2);
  EXPECT_GT(together.flow_rate_std, apart.flow_rate_std) << "A_d and A_o move Q the same way";
}

TEST(PredictionBand, ZeroWithoutStandardErrors) {
  const io::Scene s = scene();
  const fitting::RheologyFile f = fitting::read_rheology_file(kTable1);  // Table I has none
  const continuum::Q6Source q6 = continuum::uniform_q6(0.3);
  const PredictionBand band = prediction_band({s, &f, q6, false}, solve(s, f, q6));
  EXPECT_EQ(band.parameters, 0);
  EXPECT_EQ(band.solves, 0);
  EXPECT_EQ(band.flow_rate_std, 0.0);
}

TEST(PredictionBand, ClosureParametersCountOnlyForTheClosureMap) {
  const io::Scene s = scene();
  fitting::RheologyFile f = with_wall_ratio(0.03);
  f.order_closure = fitting::OrderClosure{0.05, 0.95, 1.0, 15.0};
  f.order_closure_fit.standard_error = {0.01, 0.02, 0.1, 2.0};
  for (std::size_t i = 0; i < 4; ++i) {
    f.order_closure_fit.covariance[i].fill(0.0);
    f.order_closure_fit.covariance[i][i] = std::pow(f.order_closure_fit.standard_error[i], 2);
  }
  const continuum::Q6Source closure = continuum::q6_from_closure(*f.order_closure, 0.15, "band");
  const continuum::Q6Source fixed = continuum::uniform_q6(0.3);
  const PredictionBand with_map = prediction_band({s, &f, fixed, false}, solve(s, f, fixed));
  const PredictionBand with_closure = prediction_band({s, &f, fixed, true}, solve(s, f, closure));
  EXPECT_EQ(with_map.parameters, 1);
  EXPECT_EQ(with_closure.parameters, 5);
  // the closure's spread adds to the wall ratio's (independent groups add in quadrature)
  const PredictionBand wall_only = prediction_band({s, &f, closure, false}, solve(s, f, closure));
  EXPECT_GT(with_closure.flow_rate_std, wall_only.flow_rate_std);
}

}  // namespace
}  // namespace granflow::pipeline
