#pragma once
// Exit codes of the granflow command.
#include "granflow/io/error.hpp"

namespace granflow::cli {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;      // a file, key or value is wrong (the message names it)
constexpr int kExitNotAvailable = 2;  // the command is in the contract but not built yet
constexpr int kExitNoSolution = 3;    // the physics has no answer (no steady state, ill-posed)
constexpr int kExitInternal = 4;      // a solver or library failed
constexpr int kExitUsage = 64;        // the command line itself is wrong (EX_USAGE)

inline int exit_code(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::bad_input: return kExitBadInput;
    case ErrorKind::not_available: return kExitNotAvailable;
    case ErrorKind::no_solution: return kExitNoSolution;
    case ErrorKind::internal: return kExitInternal;
  }
  return kExitInternal;
}

}  // namespace granflow::cli
