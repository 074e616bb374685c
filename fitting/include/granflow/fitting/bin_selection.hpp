#pragma once
// Which bins a rheology fit uses (docs/physics.md "Rheology"; the paper's Fig. 4 uses q6 > 0.93 and
// q6 < 0.2). The rules, applied in this order; a bin is counted by the first rule that drops it:
//   1. undefined:      a NaN among I, μ, φ, q6, mu_std, phi_std (an empty bin above the surface)
//   2. not flowing:    I < I_floor (the fixed bed; negative I too)
//   3. near the base:  height of the bin centre above y = 0 below base_exclusion
//   4. near the surface: depth of the bin centre below the free surface below surface_exclusion
//   5. near a sidewall: distance of the bin centre to the nearer sidewall below wall_exclusion
//      (0 by default: the wall columns' q6 carries the layered wall's easier shear, docs/physics.md)
// Bins without a position (CSV) pass rules 3–5. The bins left are the flowing bins (the model
// check uses all of them); of those
//   disordered:        q6 < disordered_q6_max
//   ordered:           q6 > ordered_q6_min
//   partially ordered: the rest, not fitted (counted as dropped from the fits).
#include <cstddef>
#include <string>
#include <vector>

#include "granflow/fitting/fit_data.hpp"

namespace granflow::fitting {

struct SelectionRules {
  double disordered_q6_max = 0.2;
  double ordered_q6_min = 0.93;
  double I_floor = 1e-3;
  double base_exclusion = 1.0;     // in particle diameters
  double surface_exclusion = 1.0;  // in particle diameters
  double wall_exclusion = 0.0;     // in particle diameters
};

// Throws an Error naming the rule if the thresholds are inconsistent or negative.
void validate(const SelectionRules& rules);

struct RuleCount {
  std::string rule;   // e.g. "not flowing: I < 0.001"
  std::size_t count;  // bins dropped (or selected, for the two states)
};

struct BinSelection {
  std::size_t total = 0;
  std::vector<RuleCount> dropped;  // rules 1–5 and "partially ordered", in order
  FitData flowing;                 // every bin that passed rules 1–5
  FitData disordered, ordered;     // the two groups fitted
};

BinSelection select_bins(const FitData& bins, const SelectionRules& rules);

}  // namespace granflow::fitting
