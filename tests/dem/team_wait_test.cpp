// The DEM team's barrier and flag wait (team_wait.hpp): they order the threads, and a waiter that
// has given up spinning and sleeps is woken.
#include "granflow/dem/team_wait.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace granflow::dem {
namespace {

TEST(TeamBarrier, NoThreadPassesBeforeEveryoneArrives) {
  // Each round every thread counts itself in, meets the others, and checks that all of them
  // counted; a second barrier keeps the next round's counts out of the check.
  constexpr int kThreads = 3, kRounds = 2000;
  TeamBarrier barrier(kThreads);
  std::atomic<int> arrived{0}, early{0};
  std::vector<std::thread> team;
  for (int t = 0; t < kThreads; ++t)
    team.emplace_back([&] {
      for (int round = 1; round <= kRounds; ++round) {
        arrived.fetch_add(1);
        barrier.arrive_and_wait();
        if (arrived.load() != kThreads * round) early.fetch_add(1);
        barrier.arrive_and_wait();
      }
    });
  for (std::thread& t : team) t.join();
  EXPECT_EQ(arrived.load(), kThreads * kRounds);
  EXPECT_EQ(early.load(), 0);
}

TEST(WaitUntilAtLeast, WakesAWaiterThatWentToSleep) {
  // The flag is set 100 spin limits later, so the waiter has long stopped spinning; it returns
  // only after the store, having seen the value.
  std::atomic<std::int64_t> flag{0};
  std::atomic<bool> stored{false}, stored_before_return{false};
  std::thread waiter([&] {
    wait_until_at_least(flag, 2);
    stored_before_return = stored.load();
  });
  std::this_thread::sleep_for(100 * kSpinLimit);
  flag.store(1), flag.notify_all();  // not yet: the waiter must sleep on
  std::this_thread::sleep_for(100 * kSpinLimit);
  stored = true;
  flag.store(2), flag.notify_all();
  waiter.join();
  EXPECT_TRUE(stored_before_return.load());
}

}  // namespace
}  // namespace granflow::dem
