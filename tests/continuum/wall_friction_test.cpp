// Coulomb sidewalls: the global force balance, the wall law, and the mechanism of the reference
// paper (more wall friction, less flow, and past a threshold a fixed bed that rises with μw).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "continuum_scenes.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum {
namespace {

Prediction paper_section(double mu_w, int ny = 40, int nz = 10, const std::string& method = "auto",
                         std::optional<double> q6 = std::nullopt) {
  io::Scene scene = testing::channel_scene(40.0, 28.0, "coulomb", mu_w, ny, nz, 1e-9);
  scene.continuum.method = io::choice_named<io::SolverMethod>(method);
  fitting::Rheology r = testing::table_one();
  return predict(scene, r, uniform_q6(q6.value_or(r.disordered.q6)));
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

// The lateral stress wall law ([continuum] wall_law = "lateral_stress"): τw = μw K*(I_c, q6) P,
// K* averaged over each row's bulk cells, the scene's μw standing for μpw f.
fitting::LateralStressRatio lateral_law(double k0_d, double k1_d, double k0_o, double k1_o) {
  fitting::LateralStressRatio law;
  law.k = {k0_d, k1_d, k0_o, k1_o};
  law.I_min = 0.0, law.I_max = 2.0;
  return law;
}

Prediction lateral_section(double mu_w, const fitting::LateralStressRatio& law, double q6) {
  io::Scene scene = testing::channel_scene(40.0, 28.0, "coulomb", mu_w, 40, 10, 1e-9);
  scene.continuum.wall_law = io::WallLaw::lateral_stress;
  fitting::Rheology r = testing::table_one();
  r.lateral_stress_ratio = law;
  return predict(scene, r, uniform_q6(q6));
}

// A K* that does not depend on I or q6 is the constant ratio: the flow of μw K* equals the
// constant law's flow at μw · K* to the solver's tolerance.
TEST(WallFriction, LateralStressLawWithAConstantRatioIsTheConstantLaw) {
  const double K = 0.8;
  const Prediction lateral = lateral_section(0.3, lateral_law(K, 0.0, K, 0.0), 0.3);
  const Prediction constant = paper_section(0.3 * K, 40, 10, "auto", 0.3);
  ASSERT_EQ(lateral.outcome, Outcome::flowing);
  EXPECT_NEAR(lateral.flow_rate, constant.flow_rate, 1e-7 * constant.flow_rate);
  EXPECT_NEAR(lateral.fixed_bed_height, constant.fixed_bed_height, 1e-9);
  EXPECT_EQ(lateral.field.notes.at("wall_law"), "lateral_stress");
}

// The steady state carries its own wall law: in every sliding row the wall's stress is
// μw ⟨K*(I_c, q6)⟩ P with I_c of that state's bulk cells (|z| ≤ Lz/2 − 2 d), a law whose ordered
// line falls steeply with I; and a K* that falls with I lets a faster flow slide more easily
// than the constant K* of its slowest cell would.
TEST(WallFriction, LateralStressLawHoldsAtTheSteadyState) {
  const fitting::LateralStressRatio law = lateral_law(0.82, -0.11, 1.14, -0.97);
  const fitting::Rheology r = testing::table_one();
  const double mu_w = 0.3, q6 = 0.5;
  const Prediction p = lateral_section(mu_w, law, q6);
  ASSERT_EQ(p.outcome, Outcome::flowing);
  const io::SectionMap& I = p.field.maps.at("inertial_number");
  const auto& slip = p.field.wall.at("right_slip");
  const auto& stress = p.field.wall.at("right_stress");
  const auto& P = p.field.wall.at("pressure");
  const double half_width = 5.0;
  int checked = 0;
  for (Eigen::Index j = 0; j < slip.size(); ++j) {
    if (!(slip[j] > 100.0 * p.regularisation)) continue;
    double sum = 0.0;
    int n = 0;
    for (Eigen::Index k = 0; k < I.cols(); ++k) {
      const double z = -half_width + (k + 0.5) * 1.0;
      if (half_width - std::abs(z) < 2.0) continue;
      sum += law.at(I(j, k), r.order_weight(q6)), ++n;
    }
    // s_δ(u) ≤ 5e-5 below 1 (as above); the rows are settled to 1e-4 of the largest μw (≤ 1.2 μw)
    EXPECT_NEAR(stress[j], mu_w * sum / n * P[j], 2e-4 * mu_w * P[j]) << j;
    ++checked;
  }
  EXPECT_GE(checked, 5);
  const Prediction at_slowest = lateral_section(mu_w, lateral_law(law.at(0.0, 0.0), 0.0, law.at(0.0, 1.0), 0.0), q6);
  EXPECT_GT(p.flow_rate, at_slowest.flow_rate);
}

// The walls' effective friction over their sliding rows is the constant law's μw (s_δ within 5e-5
// of 1 there), and the lateral law's μw times the rows' mean K*, between its smallest and largest.
TEST(WallFriction, SlidingWallFrictionIsTheRowsMeanRatio) {
  const Prediction constant = paper_section(0.3);
  EXPECT_NEAR(sliding_wall_friction(constant), 0.3, 5e-5 * 0.3);
  const fitting::LateralStressRatio law = lateral_law(0.82, -0.11, 1.14, -0.97);
  const Prediction lateral = lateral_section(0.3, law, 0.5);
  const double w = testing::table_one().order_weight(0.5);
  EXPECT_GT(sliding_wall_friction(lateral), 0.3 * law.at(law.I_max, w));
  EXPECT_LT(sliding_wall_friction(lateral), 0.3 * law.at(0.0, w));
}

TEST(WallFriction, LateralStressLawNeedsTheRheologysRatio) {
  io::Scene scene = testing::channel_scene(40.0, 28.0, "coulomb", 0.3, 20, 10);
  scene.continuum.wall_law = io::WallLaw::lateral_stress;
  const fitting::Rheology r = testing::table_one();
  try {
    predict(scene, r, uniform_q6(0.3));
    FAIL() << "predicted without a lateral stress ratio";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("wall_lateral_stress"), std::string::npos) << e.what();
    EXPECT_EQ(e.kind(), ErrorKind::bad_input);
  }
}

}  // namespace
}  // namespace granflow::continuum
