// H from the particle count: Lx ∫∫ φ dy dz = N (π/6) d³ (1 + p²).
#include <gtest/gtest.h>

#include <numbers>

#include "continuum_scenes.hpp"
#include "granflow/continuum/height_from_particle_count.hpp"

namespace granflow::continuum {
namespace {

TEST(MassBalance, MeanCubedDiameterOfUniformDiameters) {
  // ⟨(1 + pU)³⟩ over U uniform in [−1, 1], by the midpoint rule on 10⁶ points
  const double p = 0.1;
  const int n = 1000000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    double U = -1.0 + (i + 0.5) * 2.0 / n;
    sum += std::pow(1.0 + p * U, 3.0);
  }
  EXPECT_NEAR(total_particle_volume(n, 1.0, p), std::numbers::pi / 6.0 * sum, 1e-9 * std::numbers::pi / 6.0 * sum);
}

TEST(MassBalance, SolvedHeightHoldsTheParticleVolume) {
  fitting::Rheology r = testing::table_one();
  for (const char* walls : {"frictionless", "coulomb"}) {
    io::Scene scene = testing::channel_scene(1.0, 28.0, walls, 0.1, 40, 10, 1e-10);
    scene.continuum.height.reset();  // H from [particles] count
    scene.particles.count = 9000;
    scene.particles.polydispersity = 0.05;
    Prediction p = predict(scene, r, uniform_q6(r.disordered.q6));
    ASSERT_EQ(p.outcome, Outcome::flowing);
    const double dy = p.height / 40, dz = scene.channel.width / 10;  // uniform grid
    const double volume = scene.channel.length * p.field.map("phi").sum() * dy * dz;
    const double particles = 9000 * std::numbers::pi / 6.0 * (1.0 + 0.05 * 0.05);
    EXPECT_NEAR(volume, particles, 1e-8 * particles) << walls;
    // the paper's scene: H ≈ 40 for N = 9000 in a 20 × 10 channel
    EXPECT_GT(p.height, 35.0);
    EXPECT_LT(p.height, 45.0);
    std::printf("%s walls: H = %.6f, Q = %.4f\n", walls, p.height, p.flow_rate);
  }
}

}  // namespace
}  // namespace granflow::continuum
