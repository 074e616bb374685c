#include "granflow/continuum/bilinear_interpolation.hpp"

#include <algorithm>

namespace granflow::continuum {
namespace {

// Index i with x[i] ≤ q < x[i+1] and the weight of x[i+1], clamped to the ends.
std::pair<Eigen::Index, double> bracket(const Eigen::VectorXd& x, double q) {
  const Eigen::Index n = x.size();
  if (n == 1 || q <= x[0]) return {0, 0.0};
  if (q >= x[n - 1]) return {n - 2, 1.0};
  Eigen::Index i = std::upper_bound(x.data(), x.data() + n, q) - x.data() - 1;
  return {i, (q - x[i]) / (x[i + 1] - x[i])};
}

}  // namespace

double bilinear_interpolation(const Eigen::VectorXd& y, const Eigen::VectorXd& z, const io::SectionMap& map,
                              double yq, double zq) {
  auto [i, t] = bracket(y, yq);
  auto [k, s] = bracket(z, zq);
  const Eigen::Index i1 = std::min<Eigen::Index>(i + 1, y.size() - 1), k1 = std::min<Eigen::Index>(k + 1, z.size() - 1);
  return (1 - t) * ((1 - s) * map(i, k) + s * map(i, k1)) + t * ((1 - s) * map(i1, k) + s * map(i1, k1));
}

}  // namespace granflow::continuum
