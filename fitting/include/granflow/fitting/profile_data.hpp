#pragma once
// Fit data from a profiles file (docs/formats.md "Profiles (HDF5)"): every [iy][iz] bin becomes a FitBin
// with /mean and /std of inertial_number, mu, phi and q6, its height above the base y = 0 and its
// depth below the free surface of its column.
#include <Eigen/Core>
#include <string>

#include "granflow/fitting/fit_data.hpp"
#include "granflow/fitting/friction_measure.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::fitting {

// The free surface of one column: the height where φ(y) falls to half the column's largest φ
// (searched from the top, linear between bin centres; the top edge of the top bin if φ never
// falls that far; 0 for an empty column). y are the bin centres, bin_dy their spacing.
double free_surface_height(const Eigen::VectorXd& y, const Eigen::VectorXd& phi, double bin_dy);

// Bins of a profiles struct; source names it in messages. A file without q6 (or another of the
// four fields) is an Error. Bins with a NaN mean or std are kept (select_bins drops them as
// undefined); a negative μ, φ, q6 or std is an Error naming the bin. Negative I is kept: it is
// below any I floor, so select_bins drops it as not flowing. With the continuum measure
// (friction_measure.hpp) I, μ and μ's std are the continuum's I_c, μ_c instead.
FitData profile_bins(const io::Profiles& profiles, const std::string& source,
                     FrictionMeasure measure = FrictionMeasure::invariant);
FitData read_profile_data(const std::string& path, FrictionMeasure measure = FrictionMeasure::invariant);

}  // namespace granflow::fitting
