#pragma once
// Running one stage of the LAMMPS deck (lammps_deck.hpp) as a process in the work folder:
// `mpirun -np N lmp` (or `lmp` alone for one rank), and what its log reports.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace granflow::dem {

struct LammpsInstallation {
  std::string lmp;     // the LAMMPS executable
  std::string mpirun;  // "" when not found (one rank runs lmp directly)
};
// lmp and mpirun from PATH. Throws ErrorKind::not_available (naming `make deps-lammps`) when lmp
// is missing, or mpirun is missing and ranks > 1.
LammpsInstallation find_lammps(int ranks);

using LammpsVariables = std::vector<std::pair<std::string, std::string>>;

class LammpsStages {
 public:
  LammpsStages(LammpsInstallation lammps, int ranks, std::string folder)
      : lammps_(std::move(lammps)), ranks_(ranks), folder_(std::move(folder)) {}

  // lmp -in in.granflow -var K V ... -log NAME.log, stdout and stderr to NAME.out; the log's path.
  // Throws with LAMMPS's ERROR line if the stage fails.
  std::string run(const std::string& name, const LammpsVariables& vars) const;

 private:
  LammpsInstallation lammps_;
  int ranks_;
  std::string folder_;
};

// What one LAMMPS run reported in its log: "Loop time of T on P procs for S steps with A atoms".
struct LoopTimes {
  std::vector<double> seconds;
  std::vector<std::int64_t> steps;
};
LoopTimes read_loop_times(const std::string& log);

// The first line of a log: "LAMMPS (29 Sep 2021 - Update 2)".
std::string lammps_version(const std::string& log);

}  // namespace granflow::dem
