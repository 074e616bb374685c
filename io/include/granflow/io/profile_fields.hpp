#pragma once
// The coarse-grained fields of a profiles file (docs/formats.md "Profiles (HDF5)"), each a [ny][nz] map
// under /mean and /std. `[measure] fields` selects among these names.
#include <string>
#include <vector>

namespace granflow::io {

inline const std::vector<std::string>& profile_field_names() {
  static const std::vector<std::string> names = {
      "vx",        "vy",        "vz",        "phi",        "q6",         "q6_local",
      "u_rms",     "pressure",  "shear_stress", "mu",      "shear_rate", "inertial_number",
      "stress_xx", "stress_xy", "stress_xz", "stress_yy",  "stress_yz",  "stress_zz",
      "number_density"};
  return names;
}

}  // namespace granflow::io
