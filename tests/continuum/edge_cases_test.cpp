// Numerical stability at the edges (docs/numerics.md "Stability at the edges"): each scene ends in a finite field
// with its outcome, or in the explicit no-steady-state error; never NaN, never a silent answer.
#include <gtest/gtest.h>

#include <cmath>

#include "../io/test_files.hpp"
#include "continuum_scenes.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum {
namespace {

constexpr double kDegree = 180.0 / 3.14159265358979323846;

// Runs the scene; returns the outcome name, or "no_solution" for the explicit error.
std::string outcome_of(const io::Scene& scene, const Q6Source& q6, Prediction* out = nullptr) {
  fitting::Rheology r = testing::table_one();
  try {
    Prediction p = predict(scene, r, q6);
    for (const auto& [name, map] : p.field.maps) EXPECT_TRUE(map.allFinite()) << name;
    for (const auto& [name, values] : p.field.wall) EXPECT_TRUE(values.allFinite()) << name;
    EXPECT_TRUE(std::isfinite(p.flow_rate));
    EXPECT_GE(p.field.map("vx").minCoeff(), -1e-6 * std::max(1.0, p.field.map("vx").maxCoeff()));
    granflow::testing::ScratchFolder dir;
    io::write_field(dir.file("f.h5"), p.field);  // refuses NaN/Inf
    if (out) *out = p;
    return outcome_name(p.outcome);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::no_solution) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);  // one line
    return "no_solution";
  }
}

TEST(EdgeCases, JustAboveTheAngleOfReposeFlowsSlowly) {
  fitting::Rheology r = testing::table_one();
  const double beta = std::atan(r.disordered.mu_s) * kDegree + 0.1;
  Prediction p;
  EXPECT_EQ(outcome_of(testing::channel_scene(20.0, beta, "frictionless", 0.0, 32, 4), uniform_q6(r.disordered.q6), &p),
            "flowing");
  // Iβ = I0 (tan β − μs)/(μm − tan β) ≈ 4e-3: a slow Bagnold flow
  EXPECT_LT(p.surface_centre_velocity, 1.0);
  EXPECT_GT(p.surface_centre_velocity, 0.0);
  // with walls the same angle is held by the walls except for a surface layer, or entirely
  std::string walls = outcome_of(testing::channel_scene(20.0, beta, "coulomb", 0.1, 32, 8), uniform_q6(r.disordered.q6));
  EXPECT_TRUE(walls == "flowing" || walls == "static_bed") << walls;
  // and below it nothing moves
  Prediction rest;
  EXPECT_EQ(outcome_of(testing::channel_scene(20.0, beta - 0.2, "coulomb", 0.1, 16, 8), uniform_q6(r.disordered.q6), &rest),
            "static_bed");
  EXPECT_EQ(rest.field.map("vx").cwiseAbs().maxCoeff(), 0.0);
}

TEST(EdgeCases, NearAndBeyondTheMaximumFriction) {
  fitting::Rheology r = testing::table_one();
  const double beta_m = std::atan(r.disordered.mu_m) * kDegree;
  // near atan μm without walls: Iβ ≫ I_floor, φ(Iβ) < phi_floor: the local model breaks down
  EXPECT_EQ(outcome_of(testing::channel_scene(20.0, beta_m - 0.2, "frictionless", 0.0, 32, 4), uniform_q6(r.disordered.q6)),
            "local_model_breakdown");
  // with frictional walls: still the surface layer demands μ → μm
  std::string walls = outcome_of(testing::channel_scene(20.0, beta_m - 0.2, "coulomb", 0.3, 32, 8), uniform_q6(r.disordered.q6));
  EXPECT_TRUE(walls == "local_model_breakdown" || walls == "flowing") << walls;
  // beyond: no steady state, with walls or without
  EXPECT_EQ(outcome_of(testing::channel_scene(20.0, beta_m + 0.5, "frictionless", 0.0, 32, 4), uniform_q6(r.disordered.q6)),
            "no_solution");
  EXPECT_EQ(outcome_of(testing::channel_scene(20.0, beta_m + 0.5, "coulomb", 2.0, 32, 8), uniform_q6(r.disordered.q6)),
            "no_solution");
}

TEST(EdgeCases, WallFrictionZeroAndTwo) {
  fitting::Rheology r = testing::table_one();
  Prediction free_walls, jammed;
  EXPECT_EQ(outcome_of(testing::channel_scene(40.0, 28.0, "coulomb", 0.0, 40, 10), uniform_q6(r.disordered.q6), &free_walls),
            "flowing");
  EXPECT_EQ(free_walls.reduction, Reduction::one_d);  // μw = 0: nothing depends on z
  std::string o = outcome_of(testing::channel_scene(40.0, 28.0, "coulomb", 2.0, 40, 10), uniform_q6(r.disordered.q6), &jammed);
  EXPECT_TRUE(o == "flowing" || o == "static_bed") << o;
  if (o == "flowing") {
    EXPECT_LT(jammed.flow_rate, 1e-2 * free_walls.flow_rate);
    EXPECT_GT(jammed.fixed_bed_height, 30.0);  // only a surface layer moves
  }
}

TEST(EdgeCases, TinyGrids) {
  // 400 × 100 is in large_grid_test.cpp (label "slow", ~15 s).
  fitting::Rheology r = testing::table_one();
  Prediction p;
  EXPECT_EQ(outcome_of(testing::channel_scene(40.0, 28.0, "coulomb", 0.1, 4, 4, 1e-6), uniform_q6(r.disordered.q6), &p),
            "flowing");
  // two cells across 40 d, one across the width: the walls grip the whole column (P at the top
  // cell's centre is already that of 10 d depth), so rest is the discrete answer; any explicit
  // outcome is acceptable on a grid this coarse
  std::string o = outcome_of(testing::channel_scene(40.0, 28.0, "coulomb", 0.1, 2, 1, 1e-6), uniform_q6(r.disordered.q6));
  EXPECT_TRUE(o == "flowing" || o == "static_bed") << o;
}

TEST(EdgeCases, Q6FieldWithAJump) {
  // ordered within 2 d of each wall, disordered inside: the rheology jumps between two bins
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(40, 0.5, 39.5), z = Eigen::VectorXd::LinSpaced(10, -4.5, 4.5);
  io::SectionMap q6(40, 10);
  for (int k = 0; k < 10; ++k) q6.col(k).setConstant(std::abs(z[k]) > 3.0 ? 0.94 : 0.08);
  Q6Source jump = q6_from_map(y, z, q6, "jump");
  Prediction p;
  std::string o = outcome_of(testing::channel_scene(40.0, 28.0, "coulomb", 0.1, 40, 20), jump, &p);
  EXPECT_TRUE(o == "flowing" || o == "local_model_breakdown") << o;
  EXPECT_EQ(p.reduction, Reduction::half_width);  // the jump is mirror symmetric
  std::printf("q6 jump: %s, Q = %.3f, bed %.2f\n", o.c_str(), p.flow_rate, p.fixed_bed_height);
  // the ordered parameters everywhere at β = 28°: μm = 0.56 is barely above tan β = 0.53
  std::string ordered = outcome_of(testing::channel_scene(40.0, 28.0, "coulomb", 0.1, 40, 10), uniform_q6(0.94));
  EXPECT_TRUE(ordered == "flowing" || ordered == "local_model_breakdown") << ordered;
  std::printf("ordered: %s\n", ordered.c_str());
}

}  // namespace
}  // namespace granflow::continuum
