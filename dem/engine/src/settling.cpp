#include "granflow/dem/settling.hpp"

#include "granflow/io/error.hpp"

namespace granflow::dem {

double settle_untilted(Simulation& sim, const SettleOptions& options, const ProgressCallback& progress) {
  const Model production = sim.model();
  Model soft = production;
  soft.gravity = {0.0, -1.0, 0.0};
  soft.particle_law.kn /= options.softening;
  soft.particle_law.kt /= options.softening;
  soft.wall_law.kn /= options.softening;
  soft.wall_law.kt /= options.softening;
  soft.dt *= options.dt_factor;
  const double start = sim.time();
  sim.set_model(soft);
  const double count = static_cast<double>(sim.particles().size());
  while (sim.time() - start < options.max_time) {
    sim.advance(options.check_interval, "settling", progress);
    if (sim.time() - start >= options.min_time && sim.kinetic_energy() < options.kinetic_energy_per_particle * count) break;
  }
  Model relaxed = production;
  relaxed.gravity = {0.0, -1.0, 0.0};
  sim.set_model(relaxed);
  sim.advance(options.relax_time, "settling", progress);
  return sim.time() - start;
}

void require_settled_state_of(const io::Scene& scene, const Simulation& settled, const std::string& command) {
  if (settled.particles().size() != std::size_t(scene.particles.count))
    throw Error(command + ": the settled state has " + std::to_string(settled.particles().size()) +
                " particles, the scene " + std::to_string(scene.particles.count));
}

}  // namespace granflow::dem
