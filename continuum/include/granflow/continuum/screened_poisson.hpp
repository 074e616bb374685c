#pragma once
// The field solver of the cross-section grid: the screened Poisson problem
//
//   −∇²x + κ (x − s) = 0      in the section, κ = 1/ℓ² ≥ 0 and the source s given per cell,
//   x = value  or  ∂x/∂n = 0  on each of the four sides (base, free surface, west and east walls),
//
// on the cell-centred finite volumes of the momentum balance (docs/numerics.md "The order
// field"). Integrated over cell c of area A_c, with two-point fluxes T_f = (face length) /
// (centre-to-centre distance, half a cell to a boundary face):
//   κ_c A_c (x_c − s_c) + Σ_f T_f (x_c − x_f) = 0,
// x_f the neighbour's value or the Dirichlet value (a Neumann face carries no flux). The matrix
// K + diag(κ A) is symmetric positive definite when some side is Dirichlet or some κ > 0, and
// is factorised once (sparse LDLᵀ); every right-hand side is then one back-substitution. The
// order closure's wall influence and a nonlocal fluidity are both this problem.
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "granflow/continuum/cross_section_grid.hpp"

namespace granflow::continuum {

enum class FieldBoundaryKind { dirichlet, neumann };

struct FieldBoundary {
  FieldBoundaryKind kind = FieldBoundaryKind::neumann;
  double value = 0.0;  // dirichlet: x on the side
};

struct FieldBoundaries {
  FieldBoundary base, surface, west, east;  // y = 0, y = H, z = z_faces[0], z = z_faces[nz]
};

// Every face of the two-point stencil that carries a flux, cell by cell (c = j·nz + k) and in each
// cell base, surface, west, east: face(c, neighbour, T, value) with T_f the face's transmissibility,
// and either an interior neighbour (value unused) or neighbour −1 for a Dirichlet side with x_f =
// value. Neumann sides carry none and are skipped.
template <class Face>
void for_each_field_face(const CrossSectionGrid& grid, const FieldBoundaries& sides, Face face) {
  const int ny = grid.ny(), nz = grid.nz();
  const double H = grid.y_faces[ny], z_west = grid.z_faces[0], z_east = grid.z_faces[nz];
  for (int j = 0; j < ny; ++j) {
    for (int k = 0; k < nz; ++k) {
      const int c = grid.index(j, k);
      auto side = [&](const FieldBoundary& b, double T) {
        if (b.kind == FieldBoundaryKind::dirichlet) face(c, -1, T, b.value);
      };
      if (j > 0) face(c, grid.index(j - 1, k), grid.dz(k) / (grid.y[j] - grid.y[j - 1]), 0.0);
      else side(sides.base, grid.dz(k) / grid.y[j]);
      if (j < ny - 1) face(c, grid.index(j + 1, k), grid.dz(k) / (grid.y[j + 1] - grid.y[j]), 0.0);
      else side(sides.surface, grid.dz(k) / (H - grid.y[j]));
      if (k > 0) face(c, grid.index(j, k - 1), grid.dy(j) / (grid.z[k] - grid.z[k - 1]), 0.0);
      else side(sides.west, grid.dy(j) / (grid.z[k] - z_west));
      if (k < nz - 1) face(c, grid.index(j, k + 1), grid.dy(j) / (grid.z[k + 1] - grid.z[k]), 0.0);
      else side(sides.east, grid.dy(j) / (z_east - grid.z[k]));
    }
  }
}

class ScreenedPoisson {
 public:
  // κ per cell (c = j·nz + k), finite and ≥ 0. Throws if the problem is singular (all sides
  // Neumann and κ = 0 everywhere) or the factorisation fails.
  ScreenedPoisson(const CrossSectionGrid& grid, const Eigen::VectorXd& kappa, const FieldBoundaries& sides);

  // x for the source s per cell.
  Eigen::VectorXd solve(const Eigen::VectorXd& source) const;
  // x for (K + diag(κA)) x = b + (the Dirichlet faces' terms when with_boundary): for derivatives.
  Eigen::VectorXd solve_system(const Eigen::VectorXd& b, bool with_boundary) const;

  const Eigen::VectorXd& cell_area() const { return area_; }

 private:
  Eigen::VectorXd area_, kappa_;
  Eigen::VectorXd boundary_;  // Σ T_f x_f over each cell's Dirichlet faces
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
};

}  // namespace granflow::continuum
