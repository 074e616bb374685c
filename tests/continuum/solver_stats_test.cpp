// The counters of a prediction's solves add up, and the method names each solver once.
#include "granflow/continuum/solver_stats.hpp"

#include <gtest/gtest.h>

namespace granflow::continuum {
namespace {

TEST(SolverStats, AddsCountersAndNamesEachMethodOnce) {
  SolverStats a, b;
  a.newton_iterations = 3, a.phi_iterations = 2, a.method = "kinsol";
  b.newton_iterations = 4, b.phi_iterations = 1, b.time_steps = 7, b.method = "kinsol+cvode";
  b.last_failure = "KINSOL: KIN_LINESEARCH_NONCONV";
  a += b;
  EXPECT_EQ(a.newton_iterations, 7);
  EXPECT_EQ(a.phi_iterations, 3);
  EXPECT_EQ(a.time_steps, 7);
  EXPECT_EQ(a.method, "kinsol+cvode");
  EXPECT_EQ(a.last_failure, b.last_failure);
  SolverStats c;
  c.method = "cvode";
  c += a;
  EXPECT_EQ(c.method, "cvode+kinsol");
  SolverStats empty;
  empty += SolverStats{};
  EXPECT_EQ(empty.method, "");
}

}  // namespace
}  // namespace granflow::continuum
