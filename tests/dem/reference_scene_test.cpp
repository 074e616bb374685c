// The paper's reference scene (Lx 20, Lz 10, β 28°, μpw 1e-4, N = 3000): built from the seed,
// settled, tilted — it must accelerate (docs/physics.md: LAMMPS was still accelerating 200 time units
// after the tilt) and stay inside its walls. Slow: about a minute.
#include <gtest/gtest.h>

#include <cmath>

#include "granflow/dem/settling.hpp"
#include "granflow/dem/simulation.hpp"

namespace granflow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(ReferenceScene, SettlesTiltsAndAccelerates) {
  io::Scene scene;
  scene.channel.length = 20.0;
  scene.channel.width = 10.0;
  scene.channel.wall_friction = 1e-4;
  scene.particles.count = 3000;
  Simulation sim = Simulation::channel(scene, 0);
  // The base: a random close packed slice (φ ≈ 0.63), 20 × 10 × 1.2 d³ of it.
  EXPECT_GT(sim.base().bed_packing_fraction, 0.62);
  EXPECT_LT(sim.base().bed_packing_fraction, 0.66);
  settle_untilted(sim, {});
  // Settled: a bed of height ≈ N (π/6) / (φ Lx Lz) ≈ 13 d at φ ≈ 0.6.
  double top = 0.0;
  for (double y : sim.particles().y) top = std::max(top, y);
  EXPECT_GT(top, 10.0);
  EXPECT_LT(top, 17.0);
  EXPECT_LT(sim.kinetic_energy() / 3000.0, 1e-3);

  sim.set_gravity(gravity_at_inclination(28.0 * kPi / 180.0));
  sim.advance(1.0, "flowing");
  const double q1 = sim.flow_rate();
  double worst_wall = 0.0, lowest = 1e9;
  for (int k = 0; k < 40; ++k) {
    sim.advance(0.1, "flowing");
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      worst_wall = std::max(worst_wall, std::fabs(p.z[i]) + p.radius[i] - 5.0);
      lowest = std::min(lowest, p.y[i]);
    }
  }
  // tan 28° = 0.53 exceeds the bulk friction of L3 with nearly frictionless walls: it accelerates.
  EXPECT_GT(q1, 0.0);
  EXPECT_GT(sim.flow_rate(), 1.5 * q1);
  EXPECT_LT(worst_wall, 0.01);
  EXPECT_GT(lowest, -0.6);
}

}  // namespace
}  // namespace granflow::dem
