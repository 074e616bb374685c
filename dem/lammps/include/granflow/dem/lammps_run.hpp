#pragma once
// A profile run through LAMMPS (granflow dem --engine lammps): the schedule of run_profiles,
// driven stage by stage with `mpirun -np N lmp` (or `lmp` alone for one rank) on the deck of
// lammps_deck.hpp, each stage continuing from the restart file the previous one wrote:
//   1. the scene's own initial state (Simulation::channel: base and particles from the seed) as a
//      data file; settle untilted (softened law, the native criterion), relax, tilt — or, given a
//      settled state (options.settled, e.g. the native engine's, which run_profiles can tilt too),
//      that state as the data file, read by the first flow stage (read_data 1): no settling;
//   2. flow settle_time, then windows of the steady-state window until SteadyStateDetector passes
//      on LAMMPS's KE/N and vx (printed every observation interval) or max_steady_wait is spent;
//   3. measure sets × set_time in runs of at most frames_per_run samples; after each run its dumps
//      are coarse-grained (lammps_profiles.hpp) and deleted, so the disk holds one run's dumps.
// Every file of the run (data, deck, restarts, logs, dumps) is in the work folder.
#include <string>

#include "granflow/dem/simulation.hpp"
#include "granflow/dem/steady_state.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {

struct LammpsInstallation {
  std::string lmp;     // the LAMMPS executable
  std::string mpirun;  // "" when not found (one rank runs lmp directly)
};
// lmp and mpirun from PATH. Throws ErrorKind::not_available (naming `make deps-lammps`) when lmp
// is missing, or mpirun is missing and ranks > 1.
LammpsInstallation find_lammps(int ranks);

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

}  // namespace granflow::dem
