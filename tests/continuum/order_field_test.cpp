// The order field's screened Poisson solve (continuum/order_field.hpp): the wall influence's 1D
// limit and its convergence order, the maximum principle and the mirror symmetry, the derivative
// in ℓ² against central differences, the closure's q6 between its two values; the stress_ratio
// form: the wall form without bulk contrast, the local source far from every side, and every
// derivative against central differences.
#include <gtest/gtest.h>

#include <cmath>

#include "granflow/continuum/order_field.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum {
namespace {

// The wall influence u and ∂u/∂(ℓ²): the wall_nucleation closure with q_d = 0, q_w = 1 is q6 = u.
struct WallInfluence {
  Eigen::VectorXd u, du_dlength_squared;
};
WallInfluence wall_influence(const CrossSectionGrid& grid, double length) {
  fitting::OrderClosure unit;
  unit.q_wall = 1.0;
  unit.length_0 = length;
  const OrderFieldSolution q = order_field_with_derivatives(grid, unit, 0.0, {});
  return {q.q6, q.derivative[2] / (2.0 * length)};  // ∂q6/∂ℓ0 = ∂u/∂s · 2ℓ
}

fitting::OrderClosure wall_closure(double q_d, double q_w, double l0, double l1) {
  fitting::OrderClosure c;
  c.q_disordered = q_d, c.q_wall = q_w, c.length_0 = l0, c.length_per_wall_friction = l1;
  return c;
}

fitting::OrderClosure stress_closure(double q_d, double q_w, double l0, double l1, double q_o, double threshold,
                                     double width) {
  fitting::OrderClosure c = wall_closure(q_d, q_w, l0, l1);
  c.form = fitting::OrderClosureForm::stress_ratio;
  c.q_ordered = q_o, c.stress_ratio_threshold = threshold, c.stress_ratio_width = width;
  return c;
}

// A stress ratio that rises from 0.3 at the base to 0.6 at the top, as in a channel whose walls
// carry shear.
Eigen::VectorXd rising_stress_ratio(const CrossSectionGrid& grid) {
  Eigen::VectorXd mu(grid.cells());
  for (int j = 0; j < grid.ny(); ++j)
    for (int k = 0; k < grid.nz(); ++k) mu[grid.index(j, k)] = 0.3 + 0.3 * grid.y[j] / grid.height;
  return mu;
}

// Far from base and surface (H ≫ ℓ) the wall influence is the 1D solution between the walls,
// u = cosh(z/ℓ)/cosh(W/2ℓ); the two-point scheme is second order on a uniform grid.
double mid_height_error(int nz, double length) {
  const double W = 10.0, H = 60.0 * length;
  const CrossSectionGrid grid = make_grid(21, nz, H, -0.5 * W, 0.5 * W, 0.0);
  const WallInfluence w = wall_influence(grid, length);
  const int j = grid.ny() / 2;
  double worst = 0.0;
  for (int k = 0; k < grid.nz(); ++k) {
    const double exact = std::cosh(grid.z[k] / length) / std::cosh(0.5 * W / length);
    worst = std::max(worst, std::abs(w.u[grid.index(j, k)] - exact));
  }
  return worst;
}

TEST(OrderField, OneDimensionalLimitConvergesAtSecondOrder) {
  const double length = 1.5;
  const double e20 = mid_height_error(20, length), e40 = mid_height_error(40, length),
               e80 = mid_height_error(80, length);
  EXPECT_LT(e80, 1e-3);
  // observed order log2(e_h / e_h/2): the half-cell Dirichlet faces are first order locally, the
  // scheme second order globally; the order rises towards 2 as h/ℓ falls (1.59 from 10 to 20 cells)
  const double order_coarse = std::log2(e20 / e40), order_fine = std::log2(e40 / e80);
  EXPECT_GT(order_coarse, 1.75);
  EXPECT_GT(order_fine, 1.9);
  EXPECT_LT(order_fine, 2.1);
}

TEST(OrderField, BoundedByItsBoundaryValuesAndMirrorSymmetric) {
  const CrossSectionGrid grid = make_grid(16, 12, 20.0, -5.0, 5.0, 0.3);  // stretched towards base and walls
  const WallInfluence w = wall_influence(grid, 2.0);
  for (int j = 0; j < grid.ny(); ++j) {
    for (int k = 0; k < grid.nz(); ++k) {
      const double u = w.u[grid.index(j, k)];
      EXPECT_GT(u, 0.0);
      EXPECT_LT(u, 1.0);
      EXPECT_NEAR(u, w.u[grid.index(j, grid.nz() - 1 - k)], 1e-12);
      if (k > 0 && k < grid.nz() / 2) EXPECT_LT(u, w.u[grid.index(j, k - 1)]) << "u falls away from the west wall";
    }
  }
  // the base and the surface pull it down: the mid-height wall cell sees more of the wall
  const int wall = 0, mid = grid.ny() / 2;
  EXPECT_LT(w.u[grid.index(0, wall)], w.u[grid.index(mid, wall)]);
  EXPECT_LT(w.u[grid.index(grid.ny() - 1, wall)], w.u[grid.index(mid, wall)]);
}

TEST(OrderField, DerivativeInLengthSquaredMatchesCentralDifferences) {
  const CrossSectionGrid grid = make_grid(14, 10, 18.0, -5.0, 5.0, 0.2);
  const double length = 1.7, s = length * length, h = 1e-4 * s;
  const WallInfluence w = wall_influence(grid, length);
  const Eigen::VectorXd plus = wall_influence(grid, std::sqrt(s + h)).u;
  const Eigen::VectorXd minus = wall_influence(grid, std::sqrt(s - h)).u;
  const Eigen::VectorXd central = (plus - minus) / (2.0 * h);
  // central differences: O(h²) truncation and O(ε/h) rounding, both below 1e-7 of the scale
  EXPECT_LT((w.du_dlength_squared - central).cwiseAbs().maxCoeff(), 1e-7 * central.cwiseAbs().maxCoeff());
  EXPECT_GT(central.minCoeff(), 0.0) << "a longer screening length carries the walls' value further";
}

TEST(OrderField, ClosureLiesBetweenItsDisorderedAndWallValues) {
  const CrossSectionGrid grid = make_grid(20, 10, 30.0, -5.0, 5.0, 0.0);
  const fitting::OrderClosure closure = wall_closure(0.05, 0.95, 1.5, 25.0);
  const io::SectionMap ordered = order_field(grid, closure, 0.15, {});     // ℓ = 5.25
  const io::SectionMap disordered = order_field(grid, closure, 0.0, {});  // ℓ = 1.5
  EXPECT_GT(ordered.minCoeff(), closure.q_disordered);
  EXPECT_LT(ordered.maxCoeff(), closure.q_wall);
  const int mid = grid.ny() / 2, centre = grid.nz() / 2;
  EXPECT_GT(ordered(mid, centre), disordered(mid, centre) + 0.2) << "the longer length orders the centre";
  EXPECT_LT(disordered(mid, centre), closure.q_disordered + 0.1);
}

TEST(OrderField, RefusesANonPositiveLength) {
  const CrossSectionGrid grid = make_grid(4, 4, 5.0, -1.0, 1.0, 0.0);
  EXPECT_THROW(wall_influence(grid, 0.0), Error);
  EXPECT_THROW(wall_influence(grid, -1.0), Error);
  EXPECT_THROW(wall_influence(grid, std::nan("")), Error);
}

TEST(OrderField, StressRatioFormNeedsTheStressRatio) {
  const CrossSectionGrid grid = make_grid(6, 4, 8.0, -2.0, 2.0, 0.0);
  const fitting::OrderClosure c = stress_closure(0.05, 0.95, 1.0, 5.0, 0.8, 0.45, 0.03);
  EXPECT_THROW(order_field(grid, c, 0.1, {}), Error);
  Eigen::VectorXd mu = rising_stress_ratio(grid);
  mu[3] = std::nan("");
  EXPECT_THROW(order_field(grid, c, 0.1, mu), Error);
}

TEST(OrderField, StressRatioFormWithoutBulkContrastIsTheWallForm) {
  const CrossSectionGrid grid = make_grid(12, 8, 20.0, -5.0, 5.0, 0.2);
  const io::SectionMap wall = order_field(grid, wall_closure(0.05, 0.95, 1.2, 10.0), 0.1, {});
  const io::SectionMap same = order_field(grid, stress_closure(0.05, 0.95, 1.2, 10.0, 0.05, 0.45, 0.03), 0.1,
                                          rising_stress_ratio(grid));
  EXPECT_EQ((wall - same).cwiseAbs().maxCoeff(), 0.0);
}

TEST(OrderField, TheBulkOrdersWhereTheStressRatioIsLow) {
  // ℓ = 1 in a box 40 tall and 20 wide: far from every side q6 is the local source itself.
  const CrossSectionGrid grid = make_grid(40, 20, 40.0, -10.0, 10.0, 0.0);
  const fitting::OrderClosure c = stress_closure(0.05, 0.95, 1.0, 0.0, 0.85, 0.45, 0.01);
  const Eigen::VectorXd mu = rising_stress_ratio(grid);  // 0.45 at y = 20
  const io::SectionMap q6 = order_field(grid, c, 0.1, mu);
  const int centre = grid.nz() / 2;
  auto local_source = [&](int j) { return 0.05 + 0.8 * c.ordered_share(mu[grid.index(j, centre)]); };
  EXPECT_GT(local_source(10), 0.849) << "mu_c = 0.38: ordered";
  EXPECT_LT(local_source(30), 0.051) << "mu_c = 0.53: disordered";
  // 10 screening lengths from every side and from the transition: e^-10 of their contrast
  EXPECT_NEAR(q6(10, centre), local_source(10), 1e-3);
  EXPECT_NEAR(q6(30, centre), local_source(30), 1e-3);
  EXPECT_GT(q6.minCoeff(), 0.05 - 1e-12);
  EXPECT_LT(q6.maxCoeff(), 0.95 + 1e-12);
}

TEST(OrderField, StressRatioDerivativesMatchCentralDifferences) {
  const CrossSectionGrid grid = make_grid(14, 10, 18.0, -5.0, 5.0, 0.2);
  const Eigen::VectorXd mu = rising_stress_ratio(grid);
  const fitting::OrderClosure c = stress_closure(0.07, 0.9, 1.3, 6.0, 0.7, 0.44, 0.04);
  const double mu_pw = 0.1;
  const OrderFieldSolution at = order_field_with_derivatives(grid, c, mu_pw, mu);
  for (std::size_t i = 0; i < fitting::kMaxOrderClosureParameters; ++i) {
    fitting::OrderClosure up = c, down = c;
    const double h = 1e-6 * std::max(0.1, std::abs(c.*fitting::kOrderClosureMembers[i]));
    up.*fitting::kOrderClosureMembers[i] += h;
    down.*fitting::kOrderClosureMembers[i] -= h;
    const Eigen::VectorXd central = (order_field_with_derivatives(grid, up, mu_pw, mu).q6 -
                                     order_field_with_derivatives(grid, down, mu_pw, mu).q6) /
                                    (2.0 * h);
    // O(h²) truncation and O(ε/h) rounding: below 1e-6 of the scale
    EXPECT_LT((at.derivative[i] - central).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, central.cwiseAbs().maxCoeff()))
        << fitting::kOrderClosureParameters[i];
  }
}

}  // namespace
}  // namespace granflow::continuum
