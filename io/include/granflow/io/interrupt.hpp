#pragma once
// SIGINT and SIGTERM. By default a signal removes the temporaries write_atomically is writing and
// ends the process by that signal: a short command has nothing worth saving. A command with a
// safe point to stop at (granflow dem) calls defer_interrupts(): a signal then only sets a flag
// that the work polls (throw_if_interrupted) to stop at its next safe point; a second signal
// ends the process as by default.
#include <string>

#include "granflow/io/error.hpp"

namespace granflow::io {

// What the work throws when it finds a signal pending; the CLI exits with 128 + signal.
class Interrupted : public Error {
 public:
  Interrupted(const std::string& message, int signal) : Error(message, ErrorKind::internal), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

void install_interrupt_handlers();
void defer_interrupts();
int pending_interrupt();  // the signal received, 0 if none
void throw_if_interrupted(const std::string& where);  // throws Interrupted("WHERE: interrupted by SIGINT")

// write_atomically's list of the temporaries being written, removed by the default handler.
void register_temporary(const std::string& path);
void unregister_temporary(const std::string& path);

}  // namespace granflow::io
