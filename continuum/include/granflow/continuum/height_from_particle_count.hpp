#pragma once
// The flowing height from the particle count (mass balance):
//   Lx ∫∫ φ dy dz = Σ particle volumes = N (π/6) ⟨d³⟩,  ⟨d³⟩ = d³ (1 + p²)
// for diameters uniform in d(1 ± p) (⟨(1 + pU)³⟩ = 1 + p² for U uniform in [−1, 1]). With φ
// piecewise constant per cell and the grid scaling with H, the volume is linear in H at fixed
// cell φ, so H ← H · V_particles / (Lx ∫∫ φ) is the update between solves.
#include <cstdint>

namespace granflow::continuum {

double total_particle_volume(std::int64_t count, double diameter, double polydispersity);

// H that holds the particle volume at the given mean volume fraction over the section.
inline double height_for_volume(double particle_volume, double length, double width, double mean_phi) {
  return particle_volume / (length * width * mean_phi);
}

}  // namespace granflow::continuum
