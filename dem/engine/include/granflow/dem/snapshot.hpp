#pragma once
// Particle snapshots as LAMMPS text dump frames (OVITO and ParaView read them as a sequence):
// one file per frame, FOLDER/snapshot.STEP.dump, each written atomically (temporary and rename,
// io/atomic_file.hpp), so that a run killed at any moment leaves only whole frames, and a resumed
// run that steps again past its checkpoint replaces the frames it writes again by the same ones
// instead of appending duplicates. Each frame starts with "ITEM: TIME" (the simulated time, as
// LAMMPS's `dump_modify time yes` writes it), so that a reader needs no step-to-time rule. Columns:
// id type x y z radius diameter mass vx vy vz omegax omegay omegaz; type 1 is a flowing particle,
// type 2 a base sphere (at rest, mass 0). x is wrapped into the
// periodic box. The box is x ∈ [0, Lx), y from the base's bottom to the highest particle,
// z ∈ [−Lz/2, Lz/2], with boundary flags "pp ff ff".
#include <cstdint>
#include <string>

#include "granflow/dem/simulation.hpp"

namespace granflow::dem {

// FOLDER/snapshot.STEP.dump: the frame of the given step.
std::string snapshot_path(const std::string& folder, std::int64_t step);

// Writes the simulation's current frame into folder (created if missing).
void write_snapshot(const std::string& folder, const Simulation& sim);

// Removes the frames (snapshot.STEP.dump) of an earlier run from folder; other files stay.
void remove_snapshots(const std::string& folder);

}  // namespace granflow::dem
