#pragma once
// The sidewalls' friction in the continuum's measure (friction_measure.hpp). The continuum's wall
// law is Coulomb, |τw| = μw P_h while sliding, with the hydrostatic P_h. In a DEM flow the wall
// shear stress over P_h is below the particle–wall coefficient μpw (at the paper's base case
// σzz ≈ 0.8 σyy, and rolling contacts do not slide), so μw = c_w μpw with c_w measured:
//   on the sliding wall bins (φ ≥ 0.3, vx at the wall ≥ 5 % of the profile's largest vx, centre
//   more than 1 d from the base and from the free surface), τw is the wall's own traction from
//   its contacts (/wall/mean/shear_stress, dem/coarse_grain.hpp) when the profiles file has it;
//   files made before it was measured give σxz of the wall column extrapolated linearly to the
//   wall plane with the next column (centres 0.5 and 1.5 d from it),
//     τw = (3 σxz(0.5) − σxz(1.5)) / 2,
//   which is biased by ≈ 0.01–0.02 P_h (at μpw = 1e-4 it reads 11 % of the weight, where the
//   momentum balance of the layer leaves the walls ≈ 0), i.e. by 10–20 % of τw at μpw = 0.1;
//   c_w = Σ|τw| / Σ μpw P_h (force-weighted over all bins of all profiles), its standard error
//   the scatter of the per-bin ratios |τw|/(μpw P_h) over √n.
// Profiles with μpw < 0.01 carry no measurable wall stress and are skipped.
//
// The sliding fraction, the wall's friction on its own normal stress σw (the contacts' normal
// traction /wall/mean/normal_stress, else −σzz of the wall column), on the same bins (those with
// a σw),
//   f = Σ|τw| / Σ μpw σw,
// is the wall law's other factor where σw comes from the bulk's lateral stress ratio
// (lateral_stress_ratio.hpp): τw = μpw f σw. Its standard error is the scatter of the per-bin
// ratios over √n, as for c_w.
#include <cstddef>
#include <string>
#include <vector>

#include "granflow/io/profiles_file.hpp"

namespace granflow::fitting {

// c_w, or the sliding fraction f (the same statistics of other bin ratios).
struct WallFrictionRatio {
  double value = 1.0;
  double standard_error = 0.0;
  std::size_t n_bins = 0;
  std::size_t n_contact_bins = 0;  // of n_bins, those with τw from the wall contacts
};

// The sliding wall bins of one or more profiles: |τw| and μpw P_h of each.
struct WallBins {
  std::vector<double> wall_stress, coulomb_stress;
  std::vector<double> normal_coulomb_stress;  // μpw σw (NaN where the file has no σw)
  std::vector<bool> from_contacts;  // τw from the wall contacts (else extrapolated σxz)
  void add(const io::Profiles& profiles, const std::string& source);
};

// c_w of the bins; n_bins = 0 (and value 1) when there are none.
WallFrictionRatio wall_friction_ratio(const WallBins& bins);
// f of the bins; n_bins = 0 (and value 1) when there are none.
WallFrictionRatio wall_sliding_fraction(const WallBins& bins);

}  // namespace granflow::fitting
