#pragma once
// The structured finite-volume grid of the channel cross-section (docs/numerics.md "Finite volumes on the cross-section grid").
// y ∈ [0, H] from the base (no slip) to the free surface, z across the width. Cells are indexed
// c = j·nz + k (j along y, k along z). Optional stretching clusters cells towards the base and the
// sidewalls with smooth polynomial maps, which keep the scheme second order:
//   y = H·g(ξ),      g(ξ) = (1 − s) ξ + s ξ²                      (g'(0) = 1 − s at the base)
//   z = z0 + L·h(ξ), h on [0,1] from h̃(η) = (1 + s/2) η − (s/2) η³ on η = 2ξ − 1 ∈ [−1, 1]
//                                                                 (h̃'(±1) = 1 − s at the walls)
#include <Eigen/Core>

namespace granflow::continuum {

struct CrossSectionGrid {
  Eigen::VectorXd y_faces, z_faces;  // ny + 1 and nz + 1 face positions
  Eigen::VectorXd y, z;              // ny and nz cell centres
  double height = 0.0;

  int ny() const { return static_cast<int>(y.size()); }
  int nz() const { return static_cast<int>(z.size()); }
  int cells() const { return ny() * nz(); }
  int index(int j, int k) const { return j * nz() + k; }
  double dy(int j) const { return y_faces[j + 1] - y_faces[j]; }
  double dz(int k) const { return z_faces[k + 1] - z_faces[k]; }
  double width() const { return z_faces[nz()] - z_faces[0]; }
};

// ny × nz cells on [0, height] × [z_min, z_max]. stretching ∈ [0, 1) in y clusters towards the base;
// stretch_z_min / stretch_z_max say which z ends are walls to cluster towards (a symmetry plane is
// not): both → the symmetric wall map h, one → its half, none → uniform.
CrossSectionGrid make_grid(int ny, int nz, double height, double z_min, double z_max, double stretching,
                           bool stretch_z_min = true, bool stretch_z_max = true);

}  // namespace granflow::continuum
