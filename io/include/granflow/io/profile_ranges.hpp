#pragma once
// The physical ranges of a profiles file's values (docs/formats.md "Profiles (HDF5)"), checked
// where profiles are read, so that a damaged or hand-made file is refused with one line naming
// the file, the dataset and the bin instead of feeding nonsense to a fit, a prediction or a plot.
// NaN means "not measured" (no particle in the bin, or no neighbours for q6) and is allowed except
// where a measurement must exist; an infinity is never a measurement.
//   /mean/phi                            every bin, in [0, 1]
//   /mean/q6, q6_local, q6_noise_floor, q6_local_noise_floor, q6_excluded_fraction, q6_psi2,
//   q6_3d                                in [0, 1]
//   /mean/number_density, u_rms, q6_in_layer_neighbours; every /std map, /wall/std,
//   /fine/number_density                 at least 0
//   inside the material (φ ≥ kMaterialVolumeFraction): /mean/vx measured; /mean/pressure, mu and
//   inertial_number at least 0 (a dilute bin may show a net tension of the unclamped dashpot)
//   /grid/y, /grid/z                     finite and increasing
// The DEM's coarse-graining meets these by construction (φ and v̄ share the sphere-volume weights,
// so a bin with φ > 0 has a velocity; q6 is a magnitude of a normalised sum).
#include <string>

#include "granflow/io/profiles_file.hpp"

namespace granflow::io {

// A bin is inside the material from this volume fraction on (below it: the dilute layer above
// the surface, where single grains fly).
constexpr double kMaterialVolumeFraction = 0.3;

// Throws granflow::Error (bad input) at the first value outside its range:
// "PATH: /mean/phi[3][5] (y = 3.5, z = -1.5) is 1.2, outside [0, 1]".
void check_profile_ranges(const Profiles& profiles, const std::string& path);

}  // namespace granflow::io
