#pragma once
// Small models and particle sets shared by the DEM tests.
#include <random>

#include "granflow/dem/simulation.hpp"

namespace granflow::dem::testing {

// The paper's L3 law (kn 2e5, kt/kn 2/7, γt = γn/2) with restitution e and friction mu, no
// gravity, a box Lx × (open y) × Lz.
inline Model l3_model(double e, double mu, double mu_wall, double Lx = 10.0, double Lz = 10.0) {
  Model m;
  m.length = Lx;
  m.width = Lz;
  m.gravity = {0.0, 0.0, 0.0};
  m.particle_law.kn = 2e5;
  m.particle_law.kt = 2e5 * 2.0 / 7.0;
  m.particle_law.damping_factor = restitution_damping_factor(e);
  m.particle_law.gamma_t_over_gamma_n = 0.5;
  m.particle_law.mu = mu;
  m.wall_law = m.particle_law;
  m.wall_law.mu = mu_wall;
  m.dt = 1e-4;
  return m;
}

// n particles with diameters in [0.95, 1.05] on a jittered cubic lattice of spacing a filling
// x ∈ [0, Lx), z within the walls, y from y0 upwards; random velocities of scale v.
inline ParticleState lattice_particles(std::size_t n, double Lx, double Lz, double y0, double a, double v,
                                       std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleState s;
  const int nx = static_cast<int>(Lx / a), nz = static_cast<int>((Lz - 0.1) / a);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t layer = k / static_cast<std::size_t>(nx * nz), site = k % static_cast<std::size_t>(nx * nz);
    const double x = (static_cast<double>(site % static_cast<std::size_t>(nx)) + 0.5) * Lx / nx;
    const double z = -0.5 * Lz + (static_cast<double>(site / static_cast<std::size_t>(nx)) + 0.5) * Lz / nz;
    const double y = y0 + static_cast<double>(layer) * a;
    const double d = 1.0 + 0.05 * u(rng);
    s.add(static_cast<std::int64_t>(k), x + 0.02 * u(rng), y + 0.02 * u(rng), z + 0.02 * u(rng), d, io::kParticleDensity);
    s.vx.back() = v * u(rng), s.vy.back() = v * u(rng), s.vz.back() = v * u(rng);
  }
  return s;
}

}  // namespace granflow::dem::testing
