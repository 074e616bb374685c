// Coulomb sidewalls: the global force balance, the wall law, and the mechanism of the reference
// paper (more wall friction, less flow, and past a threshold a fixed bed that rises with μw).
#include <gtest/gtest.h>

#include <cmath>

#include "continuum_scenes.hpp"

namespace granflow::continuum {
namespace {

Prediction paper_section(double mu_w, int ny = 40, int nz = 10, const std::string& method = "auto") {
  io::Scene scene = testing::channel_scene(40.0, 28.0, "coulomb", mu_w, ny, nz, 1e-9);
  scene.continuum.method = io::choice_named<io::SolverMethod>(method);
  fitting::Rheology r = testing::table_one();
  return predict(scene, r, uniform_q6(r.disordered.q6));
}

TEST(WallFriction, GravityEqualsBasePlusWallShear) {
  // Σ_c r_c V_c = gravity − base − walls exactly (conservative fluxes), so the balance holds to
  // the solver's residual: tolerance 1e-9 per cell relative to its weight ⇒ far below 1e-6.
  for (double mu_w : {0.05, 0.3}) {
    Prediction p = paper_section(mu_w);
    ASSERT_EQ(p.outcome, Outcome::flowing);
    EXPECT_GT(p.wall_force, 0.0);
    EXPECT_LT(std::abs(p.gravity_force - p.base_force - p.wall_force) / p.gravity_force, 1e-6) << mu_w;
  }
}

TEST(WallFriction, WallStressIsMuWPWhereSlidingAndBelowWhereSticking) {
  const double mu_w = 0.3;
  Prediction p = paper_section(mu_w);
  const auto& slip = p.field.wall.at("right_slip");
  const auto& stress = p.field.wall.at("right_stress");
  const auto& P = p.field.wall.at("pressure");
  const double delta = p.regularisation;  // the regularised sign(u) switches over δ = ε d
  int sliding = 0, sticking = 0;
  for (Eigen::Index j = 0; j < slip.size(); ++j) {
    if (slip[j] > 100.0 * delta) {
      // s_δ(u) = u/√(u² + δ²) = 1 − O((δ/u)²) ≤ 5e-5 below 1
      EXPECT_NEAR(stress[j], mu_w * P[j], 5e-5 * mu_w * P[j]) << j;
      ++sliding;
    } else {
      EXPECT_LT(stress[j], mu_w * P[j]) << j;
      ++sticking;
    }
  }
  EXPECT_GT(sliding, 0);
  std::printf("mu_w = %.2f: %d sliding and %d sticking wall cells, bed %.2f\n", mu_w, sliding, sticking, p.fixed_bed_height);
}

TEST(WallFriction, FlowRateFallsAndTheFixedBedRisesWithWallFriction) {
  double previous_q = HUGE_VAL, previous_bed = -1.0;
  bool bed_seen = false;
  for (double mu_w : {0.0, 0.05, 0.1, 0.2, 0.3, 0.5}) {
    Prediction p = paper_section(mu_w);
    std::printf("mu_w = %.2f: Q = %.4f, bed = %.3f, surface u = %.3f, %ld Newton, %s, %.1f ms\n", mu_w, p.flow_rate,
                p.fixed_bed_height, p.surface_centre_velocity, p.stats.newton_iterations, p.stats.method.c_str(),
                1e3 * p.run_time_seconds);
    ASSERT_EQ(p.outcome, Outcome::flowing);
    EXPECT_LT(p.flow_rate, previous_q) << mu_w;
    if (p.fixed_bed_height > 0.0) {
      if (bed_seen) {
        EXPECT_GT(p.fixed_bed_height, previous_bed) << mu_w;
      }
      bed_seen = true;
    } else {
      EXPECT_FALSE(bed_seen) << "the bed vanished again at mu_w = " << mu_w;
    }
    previous_q = p.flow_rate;
    previous_bed = p.fixed_bed_height;
  }
  EXPECT_TRUE(bed_seen);
}

}  // namespace
}  // namespace granflow::continuum
