#include "granflow/continuum/pressure.hpp"

namespace granflow::continuum {

PressureField lithostatic_pressure(const CrossSectionGrid& grid, const Eigen::VectorXd& phi, double rho_g_cos) {
  const int ny = grid.ny(), nz = grid.nz();
  PressureField p;
  p.at_y_faces.resize((ny + 1) * nz);
  p.at_cells.resize(ny * nz);
  for (int k = 0; k < nz; ++k) {
    p.at_y_faces[ny * nz + k] = 0.0;  // stress-free surface
    for (int j = ny - 1; j >= 0; --j) {
      double above = p.at_y_faces[(j + 1) * nz + k];
      double weight = rho_g_cos * phi[grid.index(j, k)] * grid.dy(j);  // ρp g cos β φ Δy
      p.at_cells[grid.index(j, k)] = above + 0.5 * weight;
      p.at_y_faces[j * nz + k] = above + weight;
    }
  }
  return p;
}

}  // namespace granflow::continuum
