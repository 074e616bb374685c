// The bumpy base: a jammed (random close packed) bed, sliced without wall layering.
#include <gtest/gtest.h>

#include <cmath>

#include "granflow/dem/bumpy_base.hpp"

namespace granflow::dem {
namespace {

TEST(BumpyBase, IsARandomClosePackedSliceInsideTheChannel) {
  std::mt19937_64 rng(3);
  const double Lx = 20.0, Lz = 10.0, t = 1.2;
  const BumpyBase base = make_bumpy_base(Lx, Lz, t, 1.0, rng);
  // Random close packing of monodisperse spheres by fast compression: φ_J ≈ 0.64 (O'Hern et
  // al. 2003: 0.639 ± 0.001); a crystal would reach 0.74, a loose packing stays below 0.6.
  EXPECT_GT(base.bed_packing_fraction, 0.62);
  EXPECT_LT(base.bed_packing_fraction, 0.66);
  // The slice holds φ of the bed (within the counting noise of ~300 centres, ~6 %).
  EXPECT_NEAR(base.slice_packing_fraction, base.bed_packing_fraction, 0.06 * base.bed_packing_fraction);
  double min_gap = 1e9;
  for (std::size_t k = 0; k < base.size(); ++k) {
    EXPECT_GE(base.y[k], -t);
    EXPECT_LE(base.y[k], 0.0);
    EXPECT_GE(base.x[k], 0.0);
    EXPECT_LT(base.x[k], Lx);
    EXPECT_GE(base.z[k], -0.5 * Lz);
    EXPECT_LT(base.z[k], 0.5 * Lz);
    for (std::size_t l = k + 1; l < base.size(); ++l) {
      double dx = base.x[k] - base.x[l];
      dx -= Lx * std::round(dx / Lx);
      double dz = base.z[k] - base.z[l];
      dz -= Lz * std::round(dz / Lz);
      const double dy = base.y[k] - base.y[l];
      min_gap = std::min(min_gap, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  }
  // Unjammed at the final φ: overlaps vanish (minimised energy below 1e-16 per sphere).
  EXPECT_GT(min_gap, 1.0 - 1e-6);
}

TEST(BumpyBase, SameSeedSameBase) {
  std::mt19937_64 a(5), b(5), c(6);
  const BumpyBase first = make_bumpy_base(6.0, 5.0, 1.2, 1.0, a);
  EXPECT_EQ(make_bumpy_base(6.0, 5.0, 1.2, 1.0, b).x, first.x);
  EXPECT_NE(make_bumpy_base(6.0, 5.0, 1.2, 1.0, c).x, first.x);
}

}  // namespace
}  // namespace granflow::dem
