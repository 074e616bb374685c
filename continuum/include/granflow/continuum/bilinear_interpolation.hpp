#pragma once
// Bilinear interpolation of a map tabulated on increasing centres y[i], z[k], held at the edge
// values beyond the outermost centres (the q6 map onto the grid, a prediction onto DEM bins):
//   f(yq, zq) = (1−t)(1−s) f00 + (1−t) s f01 + t (1−s) f10 + t s f11.
#include "granflow/io/hdf5_file.hpp"

namespace granflow::continuum {

double bilinear_interpolation(const Eigen::VectorXd& y, const Eigen::VectorXd& z, const io::SectionMap& map,
                              double yq, double zq);

}  // namespace granflow::continuum
