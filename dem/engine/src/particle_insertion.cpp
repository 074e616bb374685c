#include "granflow/dem/particle_insertion.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "granflow/io/error.hpp"

namespace granflow::dem {

ParticleState insert_particles(const io::Scene& scene, const BumpyBase& base, std::mt19937_64& rng) {
  const double Lx = scene.channel.length, Lz = scene.channel.width;
  const double d = scene.particles.diameter, p = scene.particles.polydispersity;
  const auto count = static_cast<std::size_t>(scene.particles.count);
  const double d_max = d * (1.0 + p);
  const double spacing = 1.1 * d_max;
  const int per_row_x = static_cast<int>(std::floor(Lx / spacing));
  const int per_row_z = static_cast<int>(std::floor(Lz / spacing));
  if (per_row_x < 1 || per_row_z < 1)
    throw Error("scene " + scene.source + ": channel " + std::to_string(Lx) + " × " + std::to_string(Lz) +
                " is too small for particles of diameter " + std::to_string(d_max));
  const double cell_x = Lx / per_row_x, cell_z = Lz / per_row_z;
  const double slack_x = cell_x - d_max, slack_z = cell_z - d_max, slack_y = spacing - d_max;
  double base_top = 0.0;
  for (double y : base.y) base_top = std::max(base_top, y);
  const double first_layer = base_top + base.radius + 0.5 * spacing + 0.05 * d;

  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 0.1);  // initial velocities ~ 0.1 √(g d)
  ParticleState state;
  const std::size_t per_layer = static_cast<std::size_t>(per_row_x) * static_cast<std::size_t>(per_row_z);
  for (std::size_t n = 0; n < count; ++n) {
    const std::size_t layer = n / per_layer, site = n % per_layer;
    const std::size_t ix = site % static_cast<std::size_t>(per_row_x), iz = site / static_cast<std::size_t>(per_row_x);
    const double diameter = d * (1.0 + p * (2.0 * unit(rng) - 1.0));
    // The jitter keeps every sphere inside its site: neighbours and walls never overlap.
    const double x = (static_cast<double>(ix) + 0.5) * cell_x + (unit(rng) - 0.5) * slack_x;
    const double z = -0.5 * Lz + (static_cast<double>(iz) + 0.5) * cell_z + (unit(rng) - 0.5) * slack_z;
    const double y = first_layer + static_cast<double>(layer) * spacing + (unit(rng) - 0.5) * slack_y;
    state.add(static_cast<std::int64_t>(n), x, y, z, diameter, io::kParticleDensity);
    state.vx.back() = normal(rng);
    state.vy.back() = normal(rng);
    state.vz.back() = normal(rng);
  }
  return state;
}

}  // namespace granflow::dem
