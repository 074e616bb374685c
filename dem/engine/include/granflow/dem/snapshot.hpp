#pragma once
// Particle snapshots as LAMMPS text dump frames (OVITO and ParaView read them): one frame per
// call, appended to the file. Columns: id type x y z radius diameter vx vy vz omegax omegay
// omegaz; type 1 is a flowing particle, type 2 a base sphere (at rest). x is wrapped into the
// periodic box. The box is x ∈ [0, Lx), y from the base's bottom to the highest particle,
// z ∈ [−Lz/2, Lz/2], with boundary flags "pp ff ff".
#include <string>

#include "granflow/dem/simulation.hpp"

namespace granflow::dem {

void append_snapshot(const std::string& path, const Simulation& sim);

}  // namespace granflow::dem
