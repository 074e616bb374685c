#pragma once
// Settling the inserted particles under gravity normal to the base (no tilt), as the LAMMPS
// reference does: with a softer spring (kn/10) and a longer step (dt·3) to save wall time,
// until the kinetic energy per particle falls below a threshold (checked every check_interval)
// or max_time passes; then the production law is restored and the bed relaxed briefly.
#include "granflow/dem/simulation.hpp"

namespace granflow::dem {

struct SettleOptions {
  double kinetic_energy_per_particle = 1e-4;  // in m g d
  double check_interval = 0.5;                 // simulated time between checks
  double min_time = 2.0;
  double max_time = 100.0;
  double relax_time = 3.0;                     // with the production law afterwards: the stiffer
                                               // springs release the soft overlaps (KE/N peaks
                                               // at 0.03, then decays to 2e-4 in 2.5 time units)
  double softening = 10.0;                     // kn and kt divided by this while settling
  double dt_factor = 3.0;                      // dt multiplied by this while settling
};

// Returns the simulated settling time (soft phase and relaxation).
double settle_untilted(Simulation& sim, const SettleOptions& options, const ProgressCallback& progress = {});

// Throws unless a given settled state has the scene's particle count (`command` names the caller).
void require_settled_state_of(const io::Scene& scene, const Simulation& settled, const std::string& command);

}  // namespace granflow::dem
