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

Q6Source q6_from_profiles(const std::string& path) {
  io::Profiles p = io::read_profiles(path);
  return q6_from_map(p.y, p.z, p.field("q6"), path);
}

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
