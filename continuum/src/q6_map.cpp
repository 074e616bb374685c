#include "granflow/continuum/q6_map.hpp"

#include "granflow/continuum/bilinear_interpolation.hpp"
#include "granflow/continuum/order_field.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granflow/io/error.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::continuum {
Q6Source uniform_q6(double q6) {
  if (!std::isfinite(q6)) throw Error("--q6: the order parameter must be a finite number", ErrorKind::bad_input);
  Q6Source s;
  s.uniform = q6;
  std::ostringstream text;
  text << "uniform " << q6;
  s.source = text.str();
  return s;
}

Q6Source q6_from_map(Eigen::VectorXd y, Eigen::VectorXd z, io::SectionMap values, std::string source) {
  if (y.size() < 1 || z.size() < 1 || values.rows() != y.size() || values.cols() != z.size())
    throw Error(source + ": q6 map does not match its grid", ErrorKind::bad_input);
  if (!values.allFinite()) throw Error(source + ": q6 map has NaN or Inf", ErrorKind::bad_input);
  for (Eigen::Index i = 1; i < y.size(); ++i)
    if (!(y[i] > y[i - 1])) throw Error(source + ": q6 map's y bins are not increasing", ErrorKind::bad_input);
  for (Eigen::Index i = 1; i < z.size(); ++i)
    if (!(z[i] > z[i - 1])) throw Error(source + ": q6 map's z bins are not increasing", ErrorKind::bad_input);
  Q6Source s;
  s.kind = Q6Kind::tabulated;
  s.y = std::move(y);
  s.z = std::move(z);
  s.values = std::move(values);
  s.source = std::move(source);
  return s;
}

Q6Source q6_from_profile_map(const io::Profiles& p) {
  io::SectionMap q6 = p.field("q6");
  // Bins without a q6 (empty bins above the surface, or no particle with in-layer neighbours)
  // take the nearest measured value of their column, searching downwards first.
  const Eigen::Index ny = q6.rows();
  for (Eigen::Index k = 0; k < q6.cols(); ++k) {
    for (Eigen::Index i = 0; i < ny; ++i) {
      if (std::isfinite(q6(i, k))) continue;
      for (Eigen::Index d = 1; d < 2 * ny; ++d) {
        Eigen::Index below = i - d, above = i + d;
        if (below >= 0 && std::isfinite(p.field("q6")(below, k))) { q6(i, k) = p.field("q6")(below, k); break; }
        if (above < ny && std::isfinite(p.field("q6")(above, k))) { q6(i, k) = p.field("q6")(above, k); break; }
      }
    }
  }
  if (!q6.allFinite()) throw Error(p.scene.source + ": a column of the q6 map has no measured value", ErrorKind::bad_input);
  return q6_from_map(p.y, p.z, q6, p.scene.source);
}

Q6Source q6_from_profiles(const std::string& path) { return q6_from_profile_map(io::read_profiles(path)); }

Q6Source q6_from_closure(const fitting::OrderClosure& closure, double mu_pw, const std::string& rheology_source) {
  if (!(std::isfinite(mu_pw) && mu_pw >= 0.0))
    throw Error("order closure: the wall friction must be a non-negative number", ErrorKind::bad_input);
  Q6Source s;
  s.kind = Q6Kind::closure;
  s.closure = closure;
  s.wall_friction = mu_pw;
  s.source = "closure (" + rheology_source + ")";
  return s;
}

bool orders_on_the_flow(const Q6Source& q6) {
  return q6.kind == Q6Kind::closure && q6.closure.form == fitting::OrderClosureForm::stress_ratio;
}

io::SectionMap q6_on_grid(const Q6Source& q6, const CrossSectionGrid& grid) {
  if (q6.kind == Q6Kind::closure) {
    const StressRatioMap& m = q6.stress_ratio;
    Eigen::VectorXd mu_c = Eigen::VectorXd::Constant(grid.cells(), m.uniform);
    if (m.y.size())
      for (int j = 0; j < grid.ny(); ++j)
        for (int k = 0; k < grid.nz(); ++k)
          mu_c[grid.index(j, k)] = bilinear_interpolation(m.y, m.z, m.values, grid.y[j], grid.z[k]);
    return order_field(grid, q6.closure, q6.wall_friction, mu_c);
  }
  io::SectionMap out(grid.ny(), grid.nz());
  if (q6.kind == Q6Kind::uniform) {
    out.setConstant(q6.uniform);
    return out;
  }
  for (int j = 0; j < grid.ny(); ++j)
    for (int k = 0; k < grid.nz(); ++k) out(j, k) = bilinear_interpolation(q6.y, q6.z, q6.values, grid.y[j], grid.z[k]);
  return out;
}

}  // namespace granflow::continuum
