#pragma once
// N flowing particles placed without overlap above the bumpy base: the sites of a loose
// rectangular lattice (spacing 1.1 × the largest diameter) filled layer by layer from just above
// the base, each site jittered within its slack, diameters uniform in d(1 ± polydispersity),
// mass ∝ d³ (density ρp), small random velocities. Everything from the given random engine
// (seeded from the scene), so the same seed gives the same particles.
#include <random>

#include "granflow/dem/bumpy_base.hpp"
#include "granflow/dem/particle_state.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {

ParticleState insert_particles(const io::Scene& scene, const BumpyBase& base, std::mt19937_64& rng);

}  // namespace granflow::dem
