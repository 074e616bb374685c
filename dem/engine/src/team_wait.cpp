// Spin, then sleep (team_wait.hpp).
#include "granflow/dem/team_wait.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace granflow::dem {
namespace {

void pause_hint() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

}  // namespace

void wait_until_at_least(const std::atomic<std::int64_t>& flag, std::int64_t target) {
  using Clock = std::chrono::steady_clock;
  std::int64_t seen = flag.load(std::memory_order_acquire);
  if (seen >= target) return;
  const Clock::time_point give_up = Clock::now() + kSpinLimit;
  for (int spin = 1; seen < target; ++spin) {
    pause_hint();
    seen = flag.load(std::memory_order_acquire);
    if (seen >= target || spin % 64 != 0 || Clock::now() < give_up) continue;  // the clock costs about one pause
    // Sleep until the flag changes from what was seen; then look again.
    while (seen < target) {
      flag.wait(seen, std::memory_order_acquire);
      seen = flag.load(std::memory_order_acquire);
    }
  }
}

void TeamBarrier::arrive_and_wait() {
  const std::int64_t generation = generation_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) == members_ - 1) {
    // The last to arrive opens the next generation for everyone.
    arrived_.store(0, std::memory_order_relaxed);
    generation_.store(generation + 1, std::memory_order_release);
    generation_.notify_all();
    return;
  }
  wait_until_at_least(generation_, generation + 1);
}

}  // namespace granflow::dem
