#include "granflow/dem/crystalline_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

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

// Cells of side ≥ cutoff over the frame's bounding box (x periodic over the length when it holds
// three cells or more; otherwise one cell along x, every x compared by its minimum image).
class CellGrid {
 public:
  CellGrid(const MeasurementFrame& frame, double cutoff) : length_(frame.length) {
    lo_ = {0.0, INFINITY, INFINITY};
    Vec3 hi{0.0, -INFINITY, -INFINITY};
    for (const Vec3& p : frame.position) lo_.y = std::min(lo_.y, p.y), lo_.z = std::min(lo_.z, p.z), hi.y = std::max(hi.y, p.y), hi.z = std::max(hi.z, p.z);
    const auto cells = [&](double extent) { return std::max(1, int(std::floor(extent / cutoff))); };
    nx_ = length_ > 0.0 && cells(length_) >= 3 ? cells(length_) : 1;
    ny_ = cells(hi.y - lo_.y), nz_ = cells(hi.z - lo_.z);
    side_ = {nx_ > 1 ? length_ / nx_ : 1.0, (hi.y - lo_.y) / ny_ + 1e-12, (hi.z - lo_.z) / nz_ + 1e-12};
    members_.resize(std::size_t(nx_) * std::size_t(ny_) * std::size_t(nz_));
    for (std::size_t i = 0; i < frame.size(); ++i) members_[index(cell_of(frame.position[i]))].push_back(i);
  }
  // Calls visit(i) for the particles of the 27 cells around (and including) the cell of p.
  template <class Visit>
  void around(const Vec3& p, Visit&& visit) const {
    const std::array<int, 3> c = cell_of(p);
    for (int dx = (nx_ >= 3 ? -1 : 0); dx <= (nx_ >= 3 ? 1 : 0); ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const int x = (c[0] + dx + nx_) % nx_, y = c[1] + dy, z = c[2] + dz;
          if (y < 0 || y >= ny_ || z < 0 || z >= nz_) continue;
          for (std::size_t i : members_[index({x, y, z})]) visit(i);
        }
  }

 private:
  std::array<int, 3> cell_of(const Vec3& p) const {
    const double x = nx_ > 1 ? p.x - length_ * std::floor(p.x / length_) : 0.0;
    return {std::min(nx_ - 1, int(x / side_.x)), std::min(ny_ - 1, int((p.y - lo_.y) / side_.y)),
            std::min(nz_ - 1, int((p.z - lo_.z) / side_.z))};
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return (std::size_t(c[0]) * std::size_t(ny_) + std::size_t(c[1])) * std::size_t(nz_) + std::size_t(c[2]);
  }
  double length_;
  Vec3 lo_, side_;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::vector<std::size_t>> members_;
};

}  // namespace

std::vector<std::optional<double>> averaged_bond_order_q6(const MeasurementFrame& frame, double cutoff) {
  const std::size_t n = frame.size();
  // q_6m(j) = (1/N_j) Σ_k Y_6m(r̂_jk); Y_6m(−r̂) = Y_6m(r̂) (l even), so a bond adds the same to both ends.
  std::vector<Harmonics> q(n, Harmonics{});
  std::vector<int> count(n, 0);                    // N_j
  std::vector<std::pair<std::size_t, std::size_t>> bonds;
  const double L = frame.length, cutoff2 = cutoff * cutoff;
  const CellGrid cells(frame, cutoff);
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3& pj = frame.position[j];
    cells.around(pj, [&](std::size_t k) {
      if (k <= j) return;  // each pair once
      const Vec3& pk = frame.position[k];
      double dx = pk.x - pj.x;
      if (L > 0.0) dx -= L * std::round(dx / L);  // minimum image in periodic x
      const double dy = pk.y - pj.y, dz = pk.z - pj.z, r2 = dx * dx + dy * dy + dz * dz;
      if (r2 >= cutoff2 || r2 == 0.0) return;
      const double r = std::sqrt(r2);
      const Harmonics y = harmonics(dx / r, dy / r, dz / r);
      for (int m = 0; m <= kL; ++m) q[j][std::size_t(m)] += y[std::size_t(m)], q[k][std::size_t(m)] += y[std::size_t(m)];
      ++count[j], ++count[k];
      bonds.emplace_back(j, k);
    });
  }
  for (std::size_t j = 0; j < n; ++j)
    if (count[j] > 0)
      for (auto& value : q[j]) value /= double(count[j]);
  // q̄_6m(j) = (q_6m(j) + Σ_k q_6m(k)) / (1 + N_j), then the rotational invariant.
  std::vector<Harmonics> sum = q;
  for (const auto& [j, k] : bonds)
    for (int m = 0; m <= kL; ++m) sum[j][std::size_t(m)] += q[k][std::size_t(m)], sum[k][std::size_t(m)] += q[j][std::size_t(m)];
  std::vector<std::optional<double>> q6(n);
  for (std::size_t j = 0; j < n; ++j) {
    if (count[j] == 0) continue;
    for (auto& value : sum[j]) value /= double(count[j] + 1);
    // ≤ 1 by the addition theorem (a lone bond gives 1); round-off can land a few ulps above
    q6[j] = std::min(1.0, invariant(sum[j]));
  }
  return q6;
}

}  // namespace granflow::dem
