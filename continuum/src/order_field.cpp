#include "granflow/continuum/order_field.hpp"

#include <cmath>
#include <sstream>

#include "granflow/continuum/screened_poisson.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum {
namespace {

void require_positive_length(double length) {
  if (!(std::isfinite(length) && length > 0.0)) {
    std::ostringstream text;
    text << "order closure: the screening length ℓ = " << length << " must be positive and finite";
    throw Error(text.str(), ErrorKind::bad_input);
  }
}

// The problem of both parts: κ = 1/ℓ² and the wall influence's boundary values (1 at the walls,
// 0 at the base and the free surface); the bulk order uses the same matrix without them.
ScreenedPoisson order_problem(const CrossSectionGrid& grid, double length) {
  require_positive_length(length);
  const FieldBoundary wall{FieldBoundaryKind::dirichlet, 1.0}, disordering{FieldBoundaryKind::dirichlet, 0.0};
  return ScreenedPoisson(grid, Eigen::VectorXd::Constant(grid.cells(), 1.0 / (length * length)),
                         {disordering, disordering, wall, wall});
}

// q6, and its derivatives when asked (five more back-substitutions).
OrderFieldSolution solve_order_field(const CrossSectionGrid& grid, const fitting::OrderClosure& closure, double mu_pw,
                                     const Eigen::VectorXd& stress_ratio, bool derivatives) {
  using fitting::OrderClosureForm;
  const double length = closure.length(mu_pw);
  const ScreenedPoisson field = order_problem(grid, length);
  const double kappa = 1.0 / (length * length);
  const Eigen::VectorXd& area = field.cell_area();
  const int cells = grid.cells();
  const bool bulk = closure.form == OrderClosureForm::stress_ratio;
  if (bulk && (stress_ratio.size() != cells || !stress_ratio.allFinite()))
    throw Error("order closure: its stress_ratio form needs the flow's stress ratio at every cell, and it is not "
                "given or not finite",
                ErrorKind::bad_input);

  const double wall_contrast = closure.q_wall - closure.q_disordered;   // q_w − q_d
  const double bulk_contrast = closure.q_ordered - closure.q_disordered;  // q_o − q_d
  const Eigen::VectorXd u = field.solve(Eigen::VectorXd::Zero(cells));  // the wall influence
  OrderFieldSolution out;
  out.q6 = Eigen::VectorXd::Constant(cells, closure.q_disordered) + wall_contrast * u;
  // Ordered share S(μ_c) and the bulk order v: (K + κM) v = κ M S, zero on every side.
  Eigen::VectorXd S, v;
  if (bulk) {
    S.resize(cells);
    for (int c = 0; c < cells; ++c) S[c] = closure.ordered_share(stress_ratio[c]);
    v = field.solve_system(kappa * area.cwiseProduct(S), false);
    out.q6 += bulk_contrast * v;
  }
  if (!derivatives) return out;
  auto& d = out.derivative;
  d[0] = Eigen::VectorXd::Ones(cells) - u;  // ∂q6/∂q_d
  d[1] = u;                                 // ∂q6/∂q_w
  Eigen::VectorXd dq_ds = wall_contrast * field.solve_system(area.cwiseProduct(u) * (kappa * kappa), false);
  if (bulk) {
    Eigen::VectorXd dS_dthreshold(cells), dS_dwidth(cells);
    const double w = closure.stress_ratio_width;
    for (int c = 0; c < cells; ++c) {
      const double slope = S[c] * (1.0 - S[c]) / w;
      dS_dthreshold[c] = slope;                                                       // ∂S/∂μ* = S(1 − S)/w
      dS_dwidth[c] = slope * (stress_ratio[c] - closure.stress_ratio_threshold) / w;  // ∂S/∂w
    }
    d[0] -= v;  // ∂q6/∂q_d = 1 − u − v
    dq_ds += bulk_contrast * field.solve_system((kappa * kappa) * area.cwiseProduct(v - S), false);
    d[4] = v;   // ∂q6/∂q_o
    d[5] = bulk_contrast * field.solve_system(kappa * area.cwiseProduct(dS_dthreshold), false);
    d[6] = bulk_contrast * field.solve_system(kappa * area.cwiseProduct(dS_dwidth), false);
  }
  d[2] = dq_ds * (2.0 * length);  // ∂q6/∂ℓ0 = ∂q6/∂s · 2ℓ
  d[3] = d[2] * mu_pw;            // ∂q6/∂ℓ1 = μpw ∂q6/∂ℓ0
  return out;
}

}  // namespace

OrderFieldSolution order_field_with_derivatives(const CrossSectionGrid& grid, const fitting::OrderClosure& closure,
                                                double mu_pw, const Eigen::VectorXd& stress_ratio) {
  return solve_order_field(grid, closure, mu_pw, stress_ratio, true);
}

io::SectionMap order_field(const CrossSectionGrid& grid, const fitting::OrderClosure& closure, double mu_pw,
                           const Eigen::VectorXd& stress_ratio) {
  const Eigen::VectorXd q = solve_order_field(grid, closure, mu_pw, stress_ratio, false).q6;
  io::SectionMap q6(grid.ny(), grid.nz());
  for (int j = 0; j < grid.ny(); ++j)
    for (int k = 0; k < grid.nz(); ++k) q6(j, k) = q[grid.index(j, k)];
  return q6;
}

}  // namespace granflow::continuum
