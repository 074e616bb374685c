#pragma once
// Implementation of split_segment_over_bins (coarse_grain.hpp): the segment's parameter t ∈ [0, 1]
// is cut where it crosses a bin line y = i·dy or z = −W/2 + k·dz; each piece goes to the bin of its
// midpoint with its length fraction. Pieces outside the grid are dropped.
#include <algorithm>
#include <cmath>
#include <vector>

namespace granflow::dem {

template <class Add>
void split_segment_over_bins(const BinGrid& grid, double ya, double za, double yb, double zb, Add&& add) {
  const double z_low = -0.5 * grid.width;
  auto bin_of = [&](double y, double z, std::size_t& i, std::size_t& k) {
    double fi = std::floor(y / grid.dy), fk = std::floor((z - z_low) / grid.dz);
    if (fi < 0 || fk < 0 || fi >= static_cast<double>(grid.ny) || fk >= static_cast<double>(grid.nz)) return false;
    i = static_cast<std::size_t>(fi);
    k = static_cast<std::size_t>(fk);
    return true;
  };
  double cuts[64];  // enough for a branch of 2 d over bins of 0.1 d (BinGrid::make enforces both)
  int n = 0;
  cuts[n++] = 0.0;
  auto crossings = [&](double a, double b, double origin, double step) {
    if (a == b) return;
    double lo = std::min(a, b), hi = std::max(a, b);
    for (double line = origin + std::ceil((lo - origin) / step) * step; line < hi && n < 62; line += step) {
      double t = (line - a) / (b - a);
      if (t > 0.0 && t < 1.0) cuts[n++] = t;
    }
  };
  crossings(ya, yb, 0.0, grid.dy);
  crossings(za, zb, z_low, grid.dz);
  cuts[n++] = 1.0;
  std::sort(cuts, cuts + n);
  for (int c = 0; c + 1 < n; ++c) {
    double t = 0.5 * (cuts[c] + cuts[c + 1]), fraction = cuts[c + 1] - cuts[c];
    if (fraction <= 0.0) continue;
    std::size_t i, k;
    if (bin_of(ya + t * (yb - ya), za + t * (zb - za), i, k)) add(i, k, fraction);
  }
}

}  // namespace granflow::dem
