// The averaged 3D bond order q̄6 (dem/crystalline_order.hpp) against the lattice values of
// Steinhardt, Nelson & Ronchetti (1983) (for a perfect lattice q̄6 = q6, every particle alike):
// FCC 0.57452 in two orientations, BCC with its 14 first- and second-shell neighbours 0.51069,
// simple cubic 0.35355; an ideal gas low. The FCC with its (110) planes on the base and its
// close-packed rows along x — the ordered state of the channel flows — reads q6 = 1 and ψ2 = 1 in
// the in-layer measure from its two row neighbours alone, and 0.5745 here.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "granflow/dem/crystalline_order.hpp"
#include "granflow/dem/q6.hpp"
#include "lattices.hpp"

namespace granflow::dem {
namespace {

using Site = std::function<Vec3(int, int, int, int)>;  // cell (i, j, k), basis b → position

// A block of cells × cells × cells lattice cells of `basis` sites each, x periodic over its
// length; returns the frame and, through `interior`, the particles at least `margin` away from the
// open faces in y and z.
MeasurementFrame block(int cells, int basis, double length, const Site& site, std::vector<std::size_t>& interior,
                       double lo_y, double hi_y, double lo_z, double hi_z, double margin) {
  MeasurementFrame f;
  f.length = length;
  f.width = 100.0;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (int b = 0; b < basis; ++b) {
          Vec3 x = site(i, j, k, b);
          x.x = std::fmod(x.x + 100.0 * length, length);
          if (x.y >= lo_y + margin && x.y <= hi_y - margin && x.z >= lo_z + margin && x.z <= hi_z - margin)
            interior.push_back(f.size());
          testing::add_particle(f, x);
        }
  return f;
}

double interior_mean(const MeasurementFrame& f, const std::vector<std::size_t>& interior, double cutoff) {
  const auto q = averaged_bond_order_q6(f, cutoff);
  double sum = 0.0;
  for (std::size_t j : interior) {
    EXPECT_TRUE(q[j].has_value());
    sum += q[j].value_or(0.0);
  }
  return sum / double(interior.size());
}

// Cubic lattices with nearest-neighbour distance 1, x periodic over 8 cells, open in y and z; the
// interior lies two cut-offs inside (its neighbours' q_6m have whole shells too).
TEST(CrystallineOrder, CubicLatticesGiveSteinhardtsValues) {
  const int n = 8;
  struct Case {
    const char* name;
    double a;  // cube edge for nearest-neighbour distance 1
    std::vector<Vec3> basis;
    double expected;
  } cases[] = {
      {"fcc", std::sqrt(2.0), {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, 0.57452},
      {"bcc", 2.0 / std::sqrt(3.0), {{0, 0, 0}, {0.5, 0.5, 0.5}}, 0.51069},
      {"sc", 1.0, {{0, 0, 0}}, 0.35355},
  };
  for (const Case& c : cases) {
    std::vector<std::size_t> interior;
    const MeasurementFrame f = block(
        n, int(c.basis.size()), n * c.a,
        [&](int i, int j, int k, int b) {
          return Vec3{(i + c.basis[b].x) * c.a, (j + c.basis[b].y) * c.a, (k + c.basis[b].z) * c.a};
        },
        interior, 0.0, (n - 1) * c.a, 0.0, (n - 1) * c.a, 2.0 * kCrystallineCutoff + 0.01);
    ASSERT_GT(interior.size(), 10u) << c.name;
    EXPECT_NEAR(interior_mean(f, interior, kCrystallineCutoff), c.expected, 5e-5) << c.name;
  }
}

// FCC turned so that its (110) planes lie flat (normal y) and its [1-10] rows run along x: the
// planes are d/2 apart, each a rectangular net d × √2 d. In the x–z plane a particle has only its
// two row neighbours within ±0.1 d of its height, so the in-layer ψ6 = 1 and ψ2 = 1 (strings
// would read the same); the 3D q̄6 is FCC's.
TEST(CrystallineOrder, FccWithItsRowsAlongTheFlowIsCrystallineWhereTheInLayerBondsSeeOnlyRows) {
  const double a = std::sqrt(2.0);
  const std::vector<Vec3> basis = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  const Vec3 ex{1 / std::sqrt(2.0), -1 / std::sqrt(2.0), 0}, ey{1 / std::sqrt(2.0), 1 / std::sqrt(2.0), 0}, ez{0, 0, 1};
  const double length = 8.0;  // whole rows: the [1-10] period is d
  std::vector<std::size_t> interior;
  // Lattice points of a large cube, rotated, kept inside x ∈ [0, 8) (periodic), y, z ∈ [0, 8].
  MeasurementFrame f;
  f.length = length;
  f.width = 100.0;
  const double margin = 2.0 * kCrystallineCutoff + 0.01;
  for (int i = -16; i <= 16; ++i)
    for (int j = -16; j <= 16; ++j)
      for (int k = -8; k <= 8; ++k)
        for (const Vec3& b : basis) {
          const Vec3 r{(i + b.x) * a, (j + b.y) * a, (k + b.z) * a};
          const Vec3 x{r.x * ex.x + r.y * ex.y + r.z * ex.z, r.x * ey.x + r.y * ey.y + r.z * ey.z,
                       r.x * ez.x + r.y * ez.y + r.z * ez.z};
          if (x.x < -1e-9 || x.x >= length - 1e-9 || x.y < -1e-9 || x.y > 8.0 || x.z < -1e-9 || x.z > 8.0) continue;
          if (x.y >= margin && x.y <= 8.0 - margin && x.z >= margin && x.z <= 8.0 - margin) interior.push_back(f.size());
          testing::add_particle(f, x);
        }
  ASSERT_GT(interior.size(), 10u);
  EXPECT_NEAR(interior_mean(f, interior, kCrystallineCutoff), 0.57452, 5e-5);

  const auto bonds = in_layer_bonds(f, {1.4, 0.1});
  std::vector<int> count(f.size(), 0);
  std::vector<std::complex<double>> psi2(f.size());
  for (const InLayerBond& b : bonds) ++count[b.j], ++count[b.k], psi2[b.j] += b.e2, psi2[b.k] += b.e2;
  const auto psi6 = bond_order_psi6(f, {1.4, 0.1});
  for (std::size_t j : interior) {
    EXPECT_EQ(count[j], 2) << j;
    ASSERT_TRUE(psi6[j].has_value());
    EXPECT_NEAR(std::abs(*psi6[j]), 1.0, 1e-9);
    EXPECT_NEAR(std::abs(psi2[j]) / count[j], 1.0, 1e-9);
  }
}

// Independent uniform positions at number density 1 (≈ 9 neighbours within 1.3): no crystal.
TEST(CrystallineOrder, AnIdealGasIsFarBelowAnyCrystal) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  MeasurementFrame f;
  f.length = 10.0;
  f.width = 100.0;
  std::vector<std::size_t> interior;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    if (x.y > 2.7 && x.y < 7.3 && x.z > 2.7 && x.z < 7.3) interior.push_back(f.size());
    testing::add_particle(f, x);
  }
  const double q = interior_mean(f, interior, kCrystallineCutoff);
  EXPECT_LT(q, 0.25);
  EXPECT_GT(q, 0.05);  // the finite neighbourhoods' remaining noise: not zero
}

// A pair alone, in many directions: each particle's one bond gives q̄6 = 1 by the addition
// theorem, and never above it (round-off put such a surface particle at 1 + 9e-16, a value the
// profiles' reader refuses).
TEST(CrystallineOrder, ALoneBondIsOneAndNeverAbove) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    Vec3 u{n(rng), n(rng), n(rng)};
    const double r = std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
    MeasurementFrame f;
    f.length = 10.0;
    f.width = 100.0;
    testing::add_particle(f, Vec3{5.0, 5.0, 5.0});
    testing::add_particle(f, Vec3{5.0 + u.x / r, 5.0 + u.y / r, 5.0 + u.z / r});
    for (const std::optional<double>& q : averaged_bond_order_q6(f, kCrystallineCutoff)) {
      ASSERT_TRUE(q.has_value());
      ASSERT_LE(*q, 1.0) << "trial " << trial;
      ASSERT_NEAR(*q, 1.0, 1e-12) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace granflow::dem
