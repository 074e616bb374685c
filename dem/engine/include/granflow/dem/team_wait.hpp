#pragma once
// How the DEM's threads wait for each other: spin for a while, then sleep.
//
// A team waits a few microseconds at each of its barriers when the work is balanced; a thread
// that sleeps at once (a futex) loses its core to whatever else is runnable and needs tens of
// microseconds to get it back, which on a machine shared with background jobs of lower priority
// cost a two-thread team 80 % of its speed (2.7e6 particle-steps/s against one thread's 1.3e7).
// A thread that only spins wastes the time slice its descheduled partner needs when the other
// work has the same priority. So a waiter spins (with the CPU's pause hint) for up to
// kSpinLimit of wall time, which covers the imbalance of a step, and then sleeps on the atomic
// (std::atomic::wait) until it is notified.
#include <atomic>
#include <chrono>
#include <cstdint>

namespace granflow::dem {

inline constexpr std::chrono::microseconds kSpinLimit{50};  // ≈ 2700 pauses of 18.5 ns here

// Returns once `flag` holds at least `target`. The writer stores (release) and then calls
// flag.notify_all(), which wakes a waiter that has stopped spinning.
void wait_until_at_least(const std::atomic<std::int64_t>& flag, std::int64_t target);

// A reusable barrier for a fixed team (std::barrier's arrive_and_wait with the wait above).
class TeamBarrier {
 public:
  explicit TeamBarrier(int members) : members_(members) {}
  void arrive_and_wait();

 private:
  const int members_;
  std::atomic<int> arrived_{0};
  std::atomic<std::int64_t> generation_{0};
};

}  // namespace granflow::dem
