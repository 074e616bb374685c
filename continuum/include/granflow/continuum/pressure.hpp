#pragma once
// The pressure of a shallow granular layer: P(y, z) = ρp g cos β ∫_y^H φ(y′, z) dy′, with φ
// piecewise constant per cell, exact at the y-faces and at the cell centres.
#include <Eigen/Core>

#include "granflow/continuum/cross_section_grid.hpp"

namespace granflow::continuum {

struct PressureField {
  Eigen::VectorXd at_y_faces;  // (ny + 1)·nz, face j of column k at j·nz + k; 0 at the surface
  Eigen::VectorXd at_cells;    // ny·nz
};

// phi per cell (c = j·nz + k); rho_g_cos = ρp g cos β
PressureField lithostatic_pressure(const CrossSectionGrid& grid, const Eigen::VectorXd& phi, double rho_g_cos);

}  // namespace granflow::continuum
