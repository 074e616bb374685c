#pragma once
// The one exception type of granflow. Its message is the one line the CLI prints; its kind is
// what the CLI maps to an exit code (see cli/exit_codes.hpp).
#include <stdexcept>
#include <string>

namespace granflow {

enum class ErrorKind {
  bad_input,      // a file, key or value the user gave is wrong
  not_available,  // the command or option exists in the contract but is not built yet
  no_solution,    // the physics has no answer (no steady state, ill-posed local model)
  internal,       // a library or solver failed unexpectedly
  check_failed,   // a requested check did not pass (e.g. validate --max-error)
};

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, ErrorKind kind = ErrorKind::bad_input)
      : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace granflow
