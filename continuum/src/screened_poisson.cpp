#include "granflow/continuum/screened_poisson.hpp"

#include <cmath>
#include <vector>

#include "granflow/io/error.hpp"

namespace granflow::continuum {

ScreenedPoisson::ScreenedPoisson(const CrossSectionGrid& grid, const Eigen::VectorXd& kappa,
                                 const FieldBoundaries& sides)
    : kappa_(kappa) {
  const int ny = grid.ny(), nz = grid.nz(), cells = grid.cells();
  if (cells == 0) throw Error("field solver: the grid has no cells", ErrorKind::bad_input);
  if (kappa.size() != cells || !kappa.allFinite() || kappa.minCoeff() < 0.0)
    throw Error("field solver: the screening coefficient must be finite and non-negative in every cell",
                ErrorKind::bad_input);
  const bool any_dirichlet = sides.base.kind == FieldBoundaryKind::dirichlet ||
                             sides.surface.kind == FieldBoundaryKind::dirichlet ||
                             sides.west.kind == FieldBoundaryKind::dirichlet ||
                             sides.east.kind == FieldBoundaryKind::dirichlet;
  if (!any_dirichlet && !(kappa.maxCoeff() > 0.0))
    throw Error("field solver: all sides Neumann and no screening: the solution is not unique", ErrorKind::bad_input);

  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(5 * static_cast<std::size_t>(cells));
  area_.resize(cells);
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < nz; ++k) area_[grid.index(j, k)] = grid.dy(j) * grid.dz(k);
  boundary_ = Eigen::VectorXd::Zero(cells);
  Eigen::VectorXd diagonal = kappa_.cwiseProduct(area_);
  for_each_field_face(grid, sides, [&](int c, int neighbour, double T, double value) {
    diagonal[c] += T;
    if (neighbour >= 0) entries.emplace_back(c, neighbour, -T);
    else boundary_[c] += T * value;
  });
  for (int c = 0; c < cells; ++c) entries.emplace_back(c, c, diagonal[c]);
  Eigen::SparseMatrix<double> A(cells, cells);
  A.setFromTriplets(entries.begin(), entries.end());
  ldlt_.compute(A);
  if (ldlt_.info() != Eigen::Success)
    throw Error("field solver: the screened Poisson matrix could not be factorised", ErrorKind::no_solution);
}

Eigen::VectorXd ScreenedPoisson::solve_system(const Eigen::VectorXd& b, bool with_boundary) const {
  const Eigen::VectorXd rhs = with_boundary ? Eigen::VectorXd(b + boundary_) : b;
  Eigen::VectorXd x = ldlt_.solve(rhs);
  if (ldlt_.info() != Eigen::Success || !x.allFinite())
    throw Error("field solver: the screened Poisson solve failed", ErrorKind::no_solution);
  return x;
}

Eigen::VectorXd ScreenedPoisson::solve(const Eigen::VectorXd& source) const {
  return solve_system(kappa_.cwiseProduct(area_).cwiseProduct(source), true);  // κ A s + boundary terms
}

}  // namespace granflow::continuum
