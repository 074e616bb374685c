#pragma once
// Exit codes of the granflow command.
#include "granflow/io/error.hpp"

namespace granflow::cli {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;      // a file, key or value is wrong (the message names it)
constexpr int kExitNotAvailable = 2;  // the command is in the contract but not built yet
constexpr int kExitNoSolution = 3;    // the physics has no answer (no steady state, ill-posed)
constexpr int kExitInternal = 4;      // a solver or library failed
constexpr int kExitCheckFailed = 5;   // a requested check did not pass (validate --max-error)
constexpr int kExitUsage = 64;        // the command line itself is wrong (EX_USAGE)

inline int exit_code(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::bad_input: return kExitBadInput;
    case ErrorKind::not_available: return kExitNotAvailable;
    case ErrorKind::no_solution: return kExitNoSolution;
    case ErrorKind::internal: return kExitInternal;
    case ErrorKind::check_failed: return kExitCheckFailed;
  }
  return kExitInternal;
}

}  // namespace granflow::cli
