#pragma once
// A profile run through LAMMPS (granflow dem --engine lammps): the schedule of run_schedule.hpp
// on the engine of lammps_engine.hpp, which drives it stage by stage with `mpirun -np N lmp` (or
// `lmp` alone for one rank) on the deck of lammps_deck.hpp. It starts from the scene's own initial
// state (Simulation::channel: base and particles from the seed), settled by LAMMPS, or from a given
// settled state (options.settled, e.g. the native engine's, which run_profiles can tilt too). The
// measuring stages are runs of at most frames_per_run samples; their dumps are coarse-grained and
// deleted as the sets take them. Every file of the run (data, deck, restarts, logs, dumps) is in
// the work folder.
#include <string>

#include "granflow/dem/lammps_stages.hpp"
#include "granflow/dem/simulation.hpp"
#include "granflow/dem/steady_state.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {

struct LammpsRunOptions {
  int ranks = 1;
  std::string work_folder;              // created if missing
  SteadyStateCriterion steady;
  double observation_interval = 0.5;    // simulated time between steady-state observations
  std::size_t frames_per_run = 40;      // samples per measuring LAMMPS run
  ProgressCallback progress;            // stage and simulated time at every stage boundary
  io::Provenance provenance;
  // A settled, untilted state of this scene to tilt instead of settling the scene's own channel
  // (not owned; nullptr: the channel). LAMMPS starts it with every contact history zero.
  const Simulation* settled = nullptr;
};

io::Profiles run_lammps_profiles(const io::Scene& scene, const LammpsRunOptions& options);

// The deck, the data file of the scene's initial state, the scene and the fixed-schedule run
// script (transient = settle_time) in `folder`, for running LAMMPS elsewhere (--deck-only).
void write_lammps_work_folder(const io::Scene& scene, const std::string& folder, int ranks);
// The same for a given initial state (the data file holds it).
void write_lammps_work_folder(const io::Scene& scene, const Simulation& initial, const std::string& folder, int ranks);

}  // namespace granflow::dem
