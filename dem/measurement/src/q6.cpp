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
    if (dx * dx + dz * dz < cutoff2) bonds.push_back({j, k, std::polar(1.0, 6.0 * std::atan2(dz, dx))});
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

double first_minimum(const InLayerPairDistribution& distribution) {
  const auto& g = distribution.g;
  std::vector<double> smooth(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    double s = g[i];
    int n = 1;
    if (i > 0) s += g[i - 1], ++n;
    if (i + 1 < g.size()) s += g[i + 1], ++n;
    smooth[i] = s / n;
  }
  std::size_t peak = static_cast<std::size_t>(std::max_element(smooth.begin(), smooth.end()) - smooth.begin());
  for (std::size_t i = peak + 1; i + 1 < smooth.size(); ++i) {
    if (smooth[i] <= smooth[i - 1] && smooth[i] < smooth[i + 1]) return distribution.r[i];
  }
  throw Error("q6: the in-layer g(r) has no minimum after its first peak; set [measure] q6_cutoff");
}

}  // namespace granflow::dem
