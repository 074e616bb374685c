#include "granflow/dem/crystalline_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numeric>

namespace granflow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kL = 6;
using Harmonics = std::array<std::complex<double>, kL + 1>;  // m = 0 … 6 (m < 0 by symmetry)

// K_m = √( (2l+1)/(4π) · (l−m)!/(l+m)! ), the normalisation of Y_lm.
std::array<double, kL + 1> normalisation() {
  std::array<double, kL + 1> k{};
  for (int m = 0; m <= kL; ++m) {
    double ratio = 1.0;  // (l−m)!/(l+m)!
    for (int i = kL - m + 1; i <= kL + m; ++i) ratio /= double(i);
    k[std::size_t(m)] = std::sqrt((2.0 * kL + 1.0) / (4.0 * kPi) * ratio);
  }
  return k;
}

// Y_6m(r̂) for m = 0 … 6, r̂ = (ux, uy, uz), polar axis y: cos θ = uy, e^{iφ} = (ux + i uz)/sin θ.
// P_l^m(c) by the upward recurrence in l from P_m^m = (2m−1)!! sin^m θ (the Condon–Shortley sign
// is left out: it multiplies q_6m by a constant phase, and q̄6 only takes moduli).
Harmonics harmonics(double ux, double uy, double uz) {
  static const std::array<double, kL + 1> K = normalisation();
  const double c = uy, s = std::sqrt(std::max(0.0, 1.0 - c * c));
  const std::complex<double> phase = s > 1e-12 ? std::complex<double>(ux, uz) / s : std::complex<double>(1.0, 0.0);
  Harmonics y{};
  std::complex<double> e_m = 1.0;  // e^{imφ}
  double p_mm = 1.0;               // P_m^m
  for (int m = 0; m <= kL; ++m) {
    if (m > 0) {
      p_mm *= double(2 * m - 1) * s;
      e_m *= phase;
    }
    double p_prev = p_mm, p = p_mm;  // P_{l−1}^m, P_l^m at l = m
    if (m < kL) {
      p = c * double(2 * m + 1) * p_mm;  // P_{m+1}^m
      for (int l = m + 2; l <= kL; ++l) {
        const double next = (c * double(2 * l - 1) * p - double(l + m - 1) * p_prev) / double(l - m);
        p_prev = p;
        p = next;
      }
    }
    y[std::size_t(m)] = K[std::size_t(m)] * p * e_m;
  }
  return y;
}

// 4π/13 Σ_{m=−6}^{6} |q_6m|² = 4π/13 (|q_60|² + 2 Σ_{m>0} |q_6m|²), since q_6,−m = (−1)^m q_6m*.
double invariant(const Harmonics& q) {
  double sum = std::norm(q[0]);
  for (int m = 1; m <= kL; ++m) sum += 2.0 * std::norm(q[std::size_t(m)]);
  return std::sqrt(4.0 * kPi / (2.0 * kL + 1.0) * sum);
}

}  // namespace

std::vector<std::optional<double>> averaged_bond_order_q6(const MeasurementFrame& frame, double cutoff) {
  const std::size_t n = frame.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return frame.position[a].y < frame.position[b].y; });
  // q_6m(j) = (1/N_j) Σ_k Y_6m(r̂_jk); Y_6m(−r̂) = Y_6m(r̂) (l even), so a bond adds the same to both ends.
  std::vector<Harmonics> q(n, Harmonics{});
  std::vector<std::vector<std::size_t>> neighbours(n);
  const double L = frame.length, cutoff2 = cutoff * cutoff;
  for (std::size_t a = 0; a < n; ++a) {
    const Vec3& pj = frame.position[order[a]];
    for (std::size_t b = a + 1; b < n; ++b) {
      const Vec3& pk = frame.position[order[b]];
      const double dy = pk.y - pj.y;
      if (dy >= cutoff) break;
      double dx = pk.x - pj.x;
      if (L > 0.0) dx -= L * std::round(dx / L);  // minimum image in periodic x
      const double dz = pk.z - pj.z, r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= cutoff2 || r2 == 0.0) continue;
      const double r = std::sqrt(r2);
      const Harmonics y = harmonics(dx / r, dy / r, dz / r);
      const std::size_t j = order[a], k = order[b];
      for (int m = 0; m <= kL; ++m) q[j][std::size_t(m)] += y[std::size_t(m)], q[k][std::size_t(m)] += y[std::size_t(m)];
      neighbours[j].push_back(k);
      neighbours[k].push_back(j);
    }
  }
  for (std::size_t j = 0; j < n; ++j)
    if (!neighbours[j].empty())
      for (auto& value : q[j]) value /= double(neighbours[j].size());
  // q̄_6m(j) = (q_6m(j) + Σ_k q_6m(k)) / (1 + N_j), then the rotational invariant.
  std::vector<std::optional<double>> q6(n);
  for (std::size_t j = 0; j < n; ++j) {
    if (neighbours[j].empty()) continue;
    Harmonics mean = q[j];
    for (std::size_t k : neighbours[j])
      for (int m = 0; m <= kL; ++m) mean[std::size_t(m)] += q[k][std::size_t(m)];
    for (auto& value : mean) value /= double(neighbours[j].size() + 1);
    q6[j] = invariant(mean);
  }
  return q6;
}

}  // namespace granflow::dem
