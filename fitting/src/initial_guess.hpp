#pragma once
// Starting values for the Ceres fit by variable projection: each law is linear in two of its
// parameters once the third is fixed,
//   μ = μs + Δ w(I),  w = I/(I + I0)      (linear in μs, Δ for fixed I0)
//   φ = φmax − a x(I), x = I^b            (linear in φmax, a for fixed b)
// so a scan over I0 (log-spaced) and over b, each with a 2×2 weighted linear least-squares
// solve, finds the basin of the global minimum without a user guess.
#include <array>
#include <vector>

#include "weighted_point.hpp"

namespace granflow::fitting {

// (μs, Δ, I0) and (φmax, a, b), inside the bounds of rheology_fit.hpp.
std::array<double, 3> friction_initial_guess(const std::vector<WeightedPoint>& points);
std::array<double, 3> volume_fraction_initial_guess(const std::vector<WeightedPoint>& points);

}  // namespace granflow::fitting
