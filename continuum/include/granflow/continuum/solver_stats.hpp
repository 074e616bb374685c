#pragma once
// Counters of the SUNDIALS solves behind one prediction, and the convergence target of a solve.
#include <algorithm>
#include <string>

namespace granflow::continuum {

struct SolverStats {
  long newton_iterations = 0;      // KINSOL nonlinear iterations
  long jacobian_evaluations = 0;   // KINSOL and CVODE
  long residual_evaluations = 0;
  long linear_setups = 0;
  long time_steps = 0;             // CVODE steps
  long kinsol_failures = 0;        // KINSOL solves that did not converge (then CVODE took over)
  int continuation_steps = 0;      // regularisation levels solved
  int phi_iterations = 0;          // φ(I) ↔ P updates
  std::string method;              // "kinsol", "cvode" or "kinsol+cvode"
  std::string last_failure;        // why the last solver that gave up did ("" if none did)
};

// The counters of two solves of one prediction together (b's method and failure are the later).
inline SolverStats& operator+=(SolverStats& a, const SolverStats& b) {
  a.newton_iterations += b.newton_iterations;
  a.jacobian_evaluations += b.jacobian_evaluations;
  a.residual_evaluations += b.residual_evaluations;
  a.linear_setups += b.linear_setups;
  a.time_steps += b.time_steps;
  a.kinsol_failures += b.kinsol_failures;
  a.continuation_steps += b.continuation_steps;
  a.phi_iterations += b.phi_iterations;
  for (std::size_t begin = 0; begin < b.method.size();) {  // b's "kinsol+cvode" part by part
    std::size_t end = std::min(b.method.find('+', begin), b.method.size());
    const std::string part = b.method.substr(begin, end - begin);
    if (("+" + a.method + "+").find("+" + part + "+") == std::string::npos) a.method += (a.method.empty() ? "" : "+") + part;
    begin = end + 1;
  }
  if (!b.last_failure.empty()) a.last_failure = b.last_failure;
  return a;
}

// A steady solve is converged when max_c |r_c| / (ρp φ_c g sin β) ≤ tolerance (the residual
// relative to the local weight of the material).
struct SteadyTolerance {
  double tolerance = 1e-6;
  int max_iterations = 200;
};

}  // namespace granflow::continuum
