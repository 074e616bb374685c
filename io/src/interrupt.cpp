#include "granflow/io/interrupt.hpp"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstring>

namespace granflow::io {
namespace {

// Temporaries in progress: fixed storage, so the handler only reads memory and calls unlink(2),
// both async-signal-safe. Writes do not nest beyond a few levels (a figure inside a report).
constexpr int kSlots = 4;
char temporary_path[kSlots][PATH_MAX];
volatile sig_atomic_t temporary_used[kSlots];
volatile sig_atomic_t deferred = 0;
volatile sig_atomic_t received = 0;

void on_signal(int signal) {
  if (deferred && !received) {
    received = signal;
    return;
  }
  for (int k = 0; k < kSlots; ++k)
    if (temporary_used[k]) unlink(temporary_path[k]);
  std::signal(signal, SIG_DFL);
  raise(signal);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void defer_interrupts() { deferred = 1; }

int pending_interrupt() { return received; }

void throw_if_interrupted(const std::string& where) {
  if (received) throw Interrupted(where + ": interrupted by " + (received == SIGINT ? "SIGINT" : "SIGTERM"), received);
}

void register_temporary(const std::string& path) {
  if (path.size() >= PATH_MAX) return;
  for (int k = 0; k < kSlots; ++k) {
    if (temporary_used[k]) continue;
    std::memcpy(temporary_path[k], path.c_str(), path.size() + 1);
    temporary_used[k] = 1;
    return;
  }
}

void unregister_temporary(const std::string& path) {
  for (int k = 0; k < kSlots; ++k)
    if (temporary_used[k] && path == temporary_path[k]) temporary_used[k] = 0;
}

}  // namespace granflow::io
