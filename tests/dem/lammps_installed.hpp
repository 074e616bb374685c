#pragma once
// For the tests that run LAMMPS: whether lmp is installed, and running a deck stage in a folder.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "granflow/dem/lammps_run.hpp"
#include "granflow/io/error.hpp"

namespace granflow::testing {

inline bool lammps_installed() {
  try {
    dem::find_lammps(1);
    return true;
  } catch (const Error&) {
    return false;
  }
}

#define GRANFLOW_SKIP_WITHOUT_LAMMPS()                                                          \
  if (!::granflow::testing::lammps_installed())                                                 \
  GTEST_SKIP() << "LAMMPS (lmp) is not installed: make deps-lammps installs it"

// `lmp -in in.granflow ARGUMENTS` in folder, one rank; its exit status.
inline int run_deck(const std::string& folder, const std::string& arguments) {
  const std::string command = "cd '" + folder + "' && lmp -in in.granflow -screen none -nocite -log deck.log " +
                              arguments + " > deck.out 2>&1";
  return std::system(command.c_str());
}

}  // namespace granflow::testing
