#pragma once
// Checkpoint files: the complete state of a Simulation in HDF5 (format "granflow-dem-checkpoint",
// version 1) — model, particles (positions, velocities, angular velocities, forces, torques,
// sizes, masses, ids, sidewall histories), the base, the neighbour list with every contact
// history and its reference positions, time, step count and the random-number state — so that
// a restarted run continues exactly as the uninterrupted one (bit-identical with one thread;
// with several threads, for the same thread count). Written atomically.
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "granflow/dem/simulation.hpp"
#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/provenance.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {

inline constexpr const char* kCheckpointFormat = "granflow-dem-checkpoint";
inline constexpr int kCheckpointVersion = 1;

// Free-form run bookkeeping stored beside the state (e.g. the stage a command was in).
using RunLabels = std::map<std::string, std::string>;

struct CheckpointExtras {
  const io::Scene* scene = nullptr;            // written as /scene when given
  const io::Provenance* provenance = nullptr;  // written as /provenance when given
  RunLabels labels;                            // attributes of /run/labels
  // Writes more groups into the same file (e.g. a measurement in progress), so that the state
  // and what was measured of it are saved together, atomically.
  std::function<void(io::Hdf5Writer&)> write_more;
};

void write_checkpoint(const std::string& path, const Simulation& sim, const CheckpointExtras& extras = {});

struct LoadedCheckpoint {
  Simulation simulation;
  std::optional<io::Scene> scene;
  RunLabels labels;
};

// Reads a checkpoint; threads as for Simulation (0: all cores). Throws a one-line Error naming
// the file if it is not a readable checkpoint.
LoadedCheckpoint read_checkpoint(const std::string& path, int threads = 1);

}  // namespace granflow::dem
