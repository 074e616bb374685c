#pragma once
// LAMMPS text dumps of a channel flow as measurement frames (measurement_frame.hpp), so the
// coarse graining is the native engine's own. Two kinds of frame, told apart by their header and
// joined by timestep (lammps_deck.hpp writes both):
//   particles  dump custom: id type x y z vx vy vz diameter [mass] (omegax… may follow; without a
//              mass column m = π d³/6, the unit particle density of granflow's runs), and for the
//              sidewall contacts the 8 columns of fix wall/gran's `contacts` array, f_walls[1..8]:
//              contact flag, force on the particle (3), contact point on the wall (3), radius;
//   contacts   dump local: c_contact_ids[1..2] (compute property/local patom1 patom2) and
//              c_contact_force[1..6] (compute pair/local fx fy fz p1 p2 p3 of gran/hooke/history:
//              the normal force on the first atom, F_n = del·ccel with del = x_1 − x_2, and its
//              tangential force fs1 fs2 fs3; the force on the first atom is their sum).
// A frame may begin with "ITEM: TIME" and its value (LAMMPS's `dump_modify time yes`, granflow's
// snapshots): the frame's simulated time; without it time = step · dt.
// Type 1 atoms are the flowing particles, type 2 the base spheres. A contact of two flowing
// particles is recorded from the first; a base contact from its flowing particle (force −F and
// branch x_flowing − x_base when the base sphere comes first); a sidewall contact with branch
// x_i − contact point. Branches across the periodic x boundary use the nearest image.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "granflow/dem/measurement_frame.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {

enum class LammpsDumpKind { particles, contacts };

// Where one frame of a dump file starts.
struct LammpsDumpFrameIndex {
  std::string path;
  std::size_t line = 0;      // of "ITEM: TIMESTEP" (1-based)
  std::int64_t offset = 0;   // byte offset of that line
  std::int64_t step = 0;
  std::optional<double> time;  // from "ITEM: TIME", when the frame has one
  LammpsDumpKind kind = LammpsDumpKind::particles;
};

// Every frame of a dump file, in file order. Throws (bad_input, naming the file and line) if the
// file is missing, not a dump, truncated, or has a frame of another kind than particles/contacts.
std::vector<LammpsDumpFrameIndex> index_lammps_dump(const std::string& path);

// One particles frame and, when contacts are wanted, its contacts frame (same timestep) as a
// measurement frame of the scene: the scene's particle count of type 1 atoms (sorted by id), the
// channel's length and width; its time from the frame (or step · dt). Throws bad_input naming file and line on a
// wrong atom count, a missing column or an unparsable value.
MeasurementFrame read_lammps_frame(const io::Scene& scene, const LammpsDumpFrameIndex& particles,
                                   const LammpsDumpFrameIndex* contacts);

// The particles and contacts frames of one timestep.
struct LammpsDumpStep {
  std::optional<LammpsDumpFrameIndex> particles, contacts;
};
// The frames of these dump files by timestep (files in any order). Throws naming both places when
// a step has two frames of one kind.
std::map<std::int64_t, LammpsDumpStep> index_lammps_dump_steps(const std::vector<std::string>& paths);
// A step's measurement frame, with its contacts when `contacts`. Throws for contacts without a
// particles frame, or no contacts frame where they are wanted.
MeasurementFrame read_lammps_step(const io::Scene& scene, std::int64_t step, const LammpsDumpStep& frames, bool contacts);

}  // namespace granflow::dem
