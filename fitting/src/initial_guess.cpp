#include "initial_guess.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "granflow/fitting/rheology_fit.hpp"

namespace granflow::fitting {
namespace {

// At most this many points enter the scan (every k-th of a larger set): the scan only needs the
// basin, Ceres refines with every point.
constexpr std::size_t kScanPoints = 512;

struct LinearFit {
  double c0, c1, cost;
};

// Every k-th point, at most kScanPoints of them.
std::vector<WeightedPoint> scan_subset(const std::vector<WeightedPoint>& points) {
  const std::size_t stride = std::max<std::size_t>(1, points.size() / kScanPoints);
  std::vector<WeightedPoint> subset;
  for (std::size_t i = 0; i < points.size(); i += stride) subset.push_back(points[i]);
  return subset;
}

// Weighted least squares of value ≈ c0 + c1 f(point).
template <class F>
LinearFit linear_fit(const std::vector<WeightedPoint>& points, F f) {
  double s = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (const WeightedPoint& p : points) {
    const double w = p.weight * p.weight, x = f(p), y = p.value;
    s += w, sx += w * x, sy += w * y, sxx += w * x * x, sxy += w * x * y, syy += w * y * y;
  }
  const double det = s * sxx - sx * sx;
  if (!(std::abs(det) > 1e-300)) return {sy / s, 0.0, std::numeric_limits<double>::infinity()};
  const double c1 = (s * sxy - sx * sy) / det, c0 = (sy - c1 * sx) / s;
  // Σ w (y − c0 − c1 x)² expanded in the sums.
  const double cost = syy - 2 * c0 * sy - 2 * c1 * sxy + c0 * c0 * s + 2 * c0 * c1 * sx + c1 * c1 * sxx;
  return {c0, c1, cost};
}

double clamp_open(double v, double lower, double upper) {
  return std::clamp(v, lower + 10 * kBoundMargin, upper - 10 * kBoundMargin);
}

}  // namespace

std::array<double, 3> friction_initial_guess(const std::vector<WeightedPoint>& all_points) {
  const std::vector<WeightedPoint> points = scan_subset(all_points);
  auto [lo, hi] = std::minmax_element(points.begin(), points.end(),
                                      [](const WeightedPoint& a, const WeightedPoint& b) { return a.I < b.I; });
  const double I_min = lo->I, I_max = hi->I;
  std::array<double, 3> best{0.0, 0.0, 0.0};
  double best_cost = std::numeric_limits<double>::infinity();
  // I0 from I_min/100 to 100 I_max, 12 per decade.
  const double log_start = std::log(I_min / 100.0), log_end = std::log(I_max * 100.0);
  const int n = std::max(2, static_cast<int>(std::ceil((log_end - log_start) / std::log(10.0) * 12)));
  for (int k = 0; k <= n; ++k) {
    const double I0 = std::exp(log_start + (log_end - log_start) * k / n);
    LinearFit f = linear_fit(points, [I0](const WeightedPoint& p) { return p.I / (p.I + I0); });  // μ = μs + Δ w
    if (f.cost < best_cost) best_cost = f.cost, best = {f.c0, f.c1, I0};
  }
  const double inf = std::numeric_limits<double>::infinity();
  return {clamp_open(best[0], 0.0, inf), clamp_open(best[1], 0.0, inf), best[2]};
}

std::array<double, 3> volume_fraction_initial_guess(const std::vector<WeightedPoint>& points) {
  std::array<double, 3> best{0.0, 0.0, 1.0};
  double best_cost = std::numeric_limits<double>::infinity();
  const std::vector<WeightedPoint> subset = scan_subset(points);
  for (int k = 1; k <= 60; ++k) {
    const double b = 0.05 * k;  // b in (0, 3]
    LinearFit f = linear_fit(subset, [b](const WeightedPoint& p) { return std::exp(b * p.log_I); });  // φ = φmax − a I^b
    if (f.cost < best_cost) best_cost = f.cost, best = {f.c0, -f.c1, b};
  }
  const double inf = std::numeric_limits<double>::infinity();
  return {clamp_open(best[0], 0.0, 0.75), clamp_open(best[1], 0.0, inf), best[2]};
}

}  // namespace granflow::fitting
