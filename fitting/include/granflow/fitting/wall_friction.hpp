#pragma once
// The sidewalls' friction in the continuum's measure (friction_measure.hpp). The continuum's wall
// law is Coulomb, |τw| = μw P_h while sliding, with the hydrostatic P_h. In a DEM flow the wall
// shear stress over P_h is below the particle–wall coefficient μpw (at the paper's base case
// σzz ≈ 0.8 σyy, and rolling contacts do not slide), so μw = c_w μpw with c_w measured:
//   on the sliding wall bins (φ ≥ 0.3, vx at the wall ≥ 5 % of the profile's largest vx, centre
//   more than 1 d from the base and from the free surface), τw is σxz of the wall column
//   extrapolated linearly to the wall plane with the next column (centres 0.5 and 1.5 d from it),
//     τw = (3 σxz(0.5) − σxz(1.5)) / 2,
//   and c_w = Σ|τw| / Σ μpw P_h (force-weighted over all bins of all profiles), its standard error
//   the scatter of the per-bin ratios |τw|/(μpw P_h) over √n.
// Profiles with μpw < 0.01 carry no measurable wall stress and are skipped.
#include <cstddef>
#include <string>
#include <vector>

#include "granflow/io/profiles_file.hpp"

namespace granflow::fitting {

struct WallFrictionRatio {
  double value = 1.0;
  double standard_error = 0.0;
  std::size_t n_bins = 0;
};

// The sliding wall bins of one or more profiles: |τw| and μpw P_h of each.
struct WallBins {
  std::vector<double> wall_stress, coulomb_stress;
  void add(const io::Profiles& profiles, const std::string& source);
};

// c_w of the bins; n_bins = 0 (and value 1) when there are none.
WallFrictionRatio wall_friction_ratio(const WallBins& bins);

}  // namespace granflow::fitting
