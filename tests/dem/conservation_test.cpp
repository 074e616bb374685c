// Conservation laws of the time step: energy without damping or friction, momentum in a box
// without gravity.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem_test_models.hpp"

namespace granflow::dem {
namespace {

// A square lattice of fixed spheres at y = −0.5: a bumpy floor for a box Lx × Lz.
BumpyBase lattice_floor(double Lx, double Lz) {
  BumpyBase b;
  for (int ix = 0; ix < static_cast<int>(Lx); ++ix)
    for (int iz = 0; iz < static_cast<int>(Lz); ++iz)
      b.x.push_back(ix + 0.5), b.y.push_back(-0.5), b.z.push_back(-0.5 * Lz + iz + 0.5);
  return b;
}

TEST(Energy, ConservedWithoutDampingOrFrictionOverTenToTheFiveSteps) {
  const double Lx = 6.0, Lz = 6.0;
  Model model = testing::l3_model(1.0, 0.0, 0.0, Lx, Lz);  // e = 1: γn = γt = 0; μ = 0
  model.gravity = {0.0, -1.0, 0.0};
  // 180 particles in 5 layers (about 1.5 per d² per layer: dense), launched at speeds ~1.
  Simulation sim(model, testing::lattice_particles(180, Lx, Lz, 1.0, 1.1, 1.0, 7), lattice_floor(Lx, Lz));
  sim.step(1);
  const double e0 = sim.energy().total();
  const int steps = 100000, chunk = 100;
  std::vector<double> e;
  double worst = 0.0;
  for (int n = 0; n < steps; n += chunk) {
    sim.step(chunk);
    e.push_back(sim.energy().total());
    worst = std::max(worst, std::fabs(e.back() - e0) / std::fabs(e0));
  }
  EXPECT_LT(worst, 1e-3);
  // No drift: the mean over the last tenth equals the mean over the first tenth to well below
  // the fluctuation bound (velocity Verlet is symplectic; contacts begin and end between steps,
  // which makes random, not systematic, errors).
  const std::size_t tenth = e.size() / 10;
  double first = 0.0, last = 0.0;
  for (std::size_t k = 0; k < tenth; ++k) first += e[k], last += e[e.size() - 1 - k];
  EXPECT_LT(std::fabs(last - first) / static_cast<double>(tenth) / std::fabs(e0), 2e-4);
  // The box stayed dense and active: particles moved through many contacts.
  EXPECT_GT(sim.neighbours().builds, 10);
}

TEST(Momentum, ConservedToRoundOffWithoutGravity) {
  const double Lx = 6.0, Lz = 6.0;
  // The full law (damping, friction, rotation); frictionless sidewalls push along z only, so
  // the x and y momenta are conserved.
  Model model = testing::l3_model(0.88, 0.5, 0.0, Lx, Lz);
  Simulation sim(model, testing::lattice_particles(150, Lx, Lz, 0.0, 1.1, 1.0, 11), {});
  auto momentum = [&](int axis) {
    const auto& p = sim.particles();
    const auto& v = axis == 0 ? p.vx : p.vy;
    double sum = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) sum += p.mass[i] * v[i], scale += p.mass[i] * std::fabs(v[i]);
    return std::pair{sum, scale};
  };
  const auto [px0, scale] = momentum(0);
  const auto [py0, unused] = momentum(1);
  const double ke0 = sim.kinetic_energy();
  sim.step(5000);
  // Round-off: each step adds ~1e-16 × Σ|F| dt per particle; 5000 steps of 150 particles
  // stay far below 1e-11 of Σ m|v|.
  EXPECT_NEAR(momentum(0).first, px0, 1e-11 * scale);
  EXPECT_NEAR(momentum(1).first, py0, 1e-11 * scale);
  // Collisions did happen: damping took kinetic energy away.
  EXPECT_LT(sim.kinetic_energy(), 0.9 * ke0);
}

}  // namespace
}  // namespace granflow::dem
