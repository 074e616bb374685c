#include "granflow/continuum/q6_map.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granflow/io/error.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::continuum {
namespace {

// Position of x among increasing nodes: index i and weight t with x ≈ (1 − t) x_i + t x_{i+1},
// clamped to the end nodes.
void bracket(const Eigen::VectorXd& nodes, double x, int& i, double& t) {
  const int n = static_cast<int>(nodes.size());
  if (n == 1 || x <= nodes[0]) {
    i = 0;
    t = 0.0;
    return;
  }
  if (x >= nodes[n - 1]) {
    i = n - 2;
    t = 1.0;
    return;
  }
  i = static_cast<int>(std::upper_bound(nodes.data(), nodes.data() + n, x) - nodes.data()) - 1;
  t = (x - nodes[i]) / (nodes[i + 1] - nodes[i]);
}

}  // namespace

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
  s.tabulated = true;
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

io::SectionMap q6_on_grid(const Q6Source& q6, const CrossSectionGrid& grid) {
  io::SectionMap out(grid.ny(), grid.nz());
  if (!q6.tabulated) {
    out.setConstant(q6.uniform);
    return out;
  }
  const bool single_z = q6.z.size() == 1, single_y = q6.y.size() == 1;
  for (int j = 0; j < grid.ny(); ++j) {
    int a = 0;
    double t = 0.0;
    if (!single_y) bracket(q6.y, grid.y[j], a, t);
    for (int k = 0; k < grid.nz(); ++k) {
      int b = 0;
      double s = 0.0;
      if (!single_z) bracket(q6.z, grid.z[k], b, s);
      auto at = [&](int jj, int kk) {
        return q6.values(std::min<int>(jj, static_cast<int>(q6.y.size()) - 1),
                         std::min<int>(kk, static_cast<int>(q6.z.size()) - 1));
      };
      // bilinear: (1−t)(1−s) q00 + (1−t) s q01 + t (1−s) q10 + t s q11
      out(j, k) = (1 - t) * (1 - s) * at(a, b) + (1 - t) * s * at(a, b + 1) + t * (1 - s) * at(a + 1, b) +
                  t * s * at(a + 1, b + 1);
    }
  }
  return out;
}

}  // namespace granflow::continuum
