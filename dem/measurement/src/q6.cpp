#include "granflow/dem/q6.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

// Particle indices sorted by height, so the in-layer candidates of j are a short window.
std::vector<std::size_t> order_by_height(const MeasurementFrame& frame) {
  std::vector<std::size_t> order(frame.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return frame.position[a].y < frame.position[b].y; });
  return order;
}

// Calls visit(j, k, dx, dz) for every ordered pair of in-layer candidates with |Δy| < layer_height.
template <class Visit>
void for_each_in_layer_pair(const MeasurementFrame& frame, double layer_height, Visit&& visit) {
  std::vector<std::size_t> order = order_by_height(frame);
  const double L = frame.length;
  for (std::size_t a = 0; a < order.size(); ++a) {
    const Vec3& pj = frame.position[order[a]];
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const Vec3& pk = frame.position[order[b]];
      if (pk.y - pj.y >= layer_height) break;
      double dx = pk.x - pj.x;
      if (L > 0.0) dx -= L * std::round(dx / L);  // minimum image in periodic x
      double dz = pk.z - pj.z;
      visit(order[a], order[b], dx, dz);
    }
  }
}

}  // namespace

std::vector<InLayerBond> in_layer_bonds(const MeasurementFrame& frame, const InLayerNeighbourRule& rule) {
  std::vector<InLayerBond> bonds;
  const double cutoff2 = rule.cutoff * rule.cutoff;
  for_each_in_layer_pair(frame, rule.layer_height, [&](std::size_t j, std::size_t k, double dx, double dz) {
    if (dx * dx + dz * dz >= cutoff2) return;
    const double theta = std::atan2(dz, dx);
    bonds.push_back({j, k, std::polar(1.0, 6.0 * theta), std::polar(1.0, 2.0 * theta)});
  });
  return bonds;
}

std::vector<std::optional<std::complex<double>>> bond_order_psi6(const MeasurementFrame& frame,
                                                                 const InLayerNeighbourRule& rule) {
  std::vector<std::complex<double>> sum(frame.size());
  std::vector<int> count(frame.size(), 0);
  for (const InLayerBond& b : in_layer_bonds(frame, rule)) {
    sum[b.j] += b.e;
    sum[b.k] += b.e;
    ++count[b.j];
    ++count[b.k];
  }
  std::vector<std::optional<std::complex<double>>> psi(frame.size());
  for (std::size_t j = 0; j < frame.size(); ++j) {
    if (count[j] > 0) psi[j] = sum[j] / static_cast<double>(count[j]);
  }
  return psi;
}

InLayerPairDistribution in_layer_pair_distribution(const MeasurementFrame& frame, double layer_height,
                                                   double r_max, double dr) {
  const std::size_t bins = static_cast<std::size_t>(std::ceil(r_max / dr));
  std::vector<double> counts(bins, 0.0);
  double candidates = 0.0;  // ordered pairs j→k within the layer, at any in-plane distance
  for_each_in_layer_pair(frame, layer_height, [&](std::size_t, std::size_t, double dx, double dz) {
    candidates += 2.0;
    double r = std::sqrt(dx * dx + dz * dz);
    if (r < r_max) counts[static_cast<std::size_t>(r / dr)] += 2.0;
  });
  // In a homogeneous layer the candidates spread uniformly over the in-plane area Lx·Lz, so the
  // ideal count in the annulus (r0, r1) is candidates · π(r1² − r0²)/(Lx·Lz) and g → 1 far away.
  const double area = frame.length * frame.width;
  InLayerPairDistribution d;
  for (std::size_t b = 0; b < bins; ++b) {
    double r0 = double(b) * dr, r1 = r0 + dr;
    double ideal = candidates * 3.14159265358979323846 * (r1 * r1 - r0 * r0) / area;
    d.r.push_back(r0 + 0.5 * dr);
    d.g.push_back(ideal > 0.0 ? counts[b] / ideal : 0.0);
  }
  return d;
}

// S(r) = (1/|W(r)|) Σ_{r' ∈ W(r)} g(r'), W(r) = the bins within ±0.05 d of r. Over the window
// [1.15 d, 1.6 d] with mean S̄, the cut-off is the depth-weighted centre of the trough,
//   r_c = Σ r_i w_i / Σ w_i,  w_i = max(0, S̄ − S(r_i)),
// which does not jump between the shallow dips of a broad minimum as its lowest bin does.
double first_minimum(const InLayerPairDistribution& distribution, double diameter) {
  const auto& g = distribution.g;
  const auto& r = distribution.r;
  if (g.size() < 3) throw Error("q6: the in-layer g(r) has too few bins; set [measure] q6_cutoff");
  const double dr = r[1] - r[0];
  const long half = std::max(1L, std::lround(kCutoffSmoothing * diameter / dr));
  std::vector<double> smooth(g.size());
  for (long i = 0; i < long(g.size()); ++i) {
    double s = 0.0;
    int n = 0;
    for (long m = std::max(0L, i - half); m <= std::min(long(g.size()) - 1, i + half); ++m) s += g[std::size_t(m)], ++n;
    smooth[std::size_t(i)] = s / n;
  }
  const double lo = kCutoffWindow[0] * diameter, hi = kCutoffWindow[1] * diameter;
  double peak = 0.0, mean = 0.0, lowest = INFINITY;
  int in_window = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (r[i] < lo) peak = std::max(peak, smooth[i]);
    else if (r[i] <= hi) mean += smooth[i], ++in_window, lowest = std::min(lowest, smooth[i]);
  }
  // No neighbour shell: nothing below the window stands above the trough.
  if (in_window == 0 || peak <= lowest || !(mean / in_window > lowest))
    throw Error("q6: the in-layer g(r) has no first peak before a trough in [1.15 d, 1.6 d]; set [measure] q6_cutoff");
  mean /= in_window;
  double sum_w = 0.0, sum_rw = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (r[i] < lo || r[i] > hi || smooth[i] >= mean) continue;
    sum_w += mean - smooth[i];
    sum_rw += r[i] * (mean - smooth[i]);
  }
  return sum_rw / sum_w;
}

}  // namespace granflow::dem
