#pragma once
// The order parameter q6 on the continuum grid: a uniform value, or the q6 map of a profiles file
// (its bin centres) interpolated bilinearly to the cell centres, held constant beyond the outermost
// bin centres. Without a q6 input the whole section is disordered (q6 = q̄6 of the disordered fit).
#include <string>

#include "granflow/continuum/cross_section_grid.hpp"
#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::continuum {

// q6 as a function of the cross-section: either uniform or a tabulated map on bin centres.
struct Q6Source {
  double uniform = 0.0;
  bool tabulated = false;
  Eigen::VectorXd y, z;  // bin centres (increasing)
  io::SectionMap values; // [ny][nz]
  std::string source;    // for messages and notes: "uniform 0.08" or the profiles file name
};

Q6Source uniform_q6(double q6);
// The /mean/q6 map of profiles; bins without a value (empty, above the surface) take the
// nearest measured value of their column. Throws naming the file if it has no q6 map.
Q6Source q6_from_profile_map(const io::Profiles& profiles);
Q6Source q6_from_profiles(const std::string& path);
Q6Source q6_from_map(Eigen::VectorXd y, Eigen::VectorXd z, io::SectionMap values, std::string source);

// q6 at every cell centre of the grid, [ny][nz].
io::SectionMap q6_on_grid(const Q6Source& q6, const CrossSectionGrid& grid);

}  // namespace granflow::continuum
