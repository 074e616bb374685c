#include "granflow/dem/sphere_bin_volume.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace granflow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Reference by a different route: a fine midpoint rule in y over the exact disc-strip area.
double reference_volume(double R, double yc, double zc, double y0, double y1, double z0, double z1) {
  auto below = [](double rho, double t) {
    if (t >= rho) return kPi * rho * rho;
    if (t <= -rho) return 0.0;
    return rho * rho * (0.5 * kPi + std::asin(t / rho)) + t * std::sqrt(rho * rho - t * t);
  };
  const int n = 200000;
  double a = std::max(y0, yc - R), b = std::min(y1, yc + R), sum = 0.0;
  if (b <= a) return 0.0;
  double h = (b - a) / n;
  for (int i = 0; i < n; ++i) {
    double s = a + (i + 0.5) * h - yc;
    double rho = std::sqrt(std::max(R * R - s * s, 0.0));
    sum += (below(rho, z1 - zc) - below(rho, z0 - zc)) * h;
  }
  return sum;
}

TEST(SphereBinVolume, SymmetricCutsAreExactFractions) {
  const double R = 0.5, V = 4.0 / 3.0 * kPi * R * R * R;
  EXPECT_NEAR(sphere_bin_volume(R, 0.0, 0.0, -1, 1, -1, 1), V, 1e-15);
  EXPECT_NEAR(sphere_bin_volume(R, 0.0, 0.0, 0, 1, -1, 1), V / 2, 1e-15);
  EXPECT_NEAR(sphere_bin_volume(R, 0.0, 0.0, -1, 1, 0, 1), V / 2, 1e-14);
  EXPECT_NEAR(sphere_bin_volume(R, 0.0, 0.0, 0, 1, 0, 1), V / 4, 1e-14);
  EXPECT_EQ(sphere_bin_volume(R, 0.0, 0.0, 0.6, 1, -1, 1), 0.0);
}

// The requirement is 1e-4 of a sphere's volume; the quadrature does much better, 1e-9 is the
// level the midpoint reference (h² error with n = 2e5) can certify.
TEST(SphereBinVolume, MatchesAnIndependentQuadratureAnywhere) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  const double R = 0.52, V = 4.0 / 3.0 * kPi * R * R * R;
  for (int trial = 0; trial < 40; ++trial) {
    double yc = u(rng), zc = u(rng);
    double got = sphere_bin_volume(R, yc, zc, 0.0, 1.0, -0.3, 0.7);
    double want = reference_volume(R, yc, zc, 0.0, 1.0, -0.3, 0.7);
    EXPECT_NEAR(got, want, 1e-9 * V) << yc << " " << zc;
  }
  // The hardest case: a plane almost tangent to the sphere (t → ±R) and one through the centre.
  for (double zc : {-0.3 + R - 1e-7, -0.3 + 1e-9, 0.7 - R + 1e-5}) {
    EXPECT_NEAR(sphere_bin_volume(R, 0.41, zc, 0.0, 1.0, -0.3, 0.7),
                reference_volume(R, 0.41, zc, 0.0, 1.0, -0.3, 0.7), 1e-9 * V);
  }
}

TEST(SphereBinVolume, ASphereSplitAcrossBinsSumsToItsVolume) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double dy : {1.0, 0.5, 0.3}) {
    for (int trial = 0; trial < 20; ++trial) {
      const double R = 0.45 + 0.1 * u(rng), V = 4.0 / 3.0 * kPi * R * R * R;
      double yc = 3.0 + u(rng), zc = u(rng), sum = 0.0;
      for (double y0 = 0.0; y0 < 6.0; y0 += dy)
        for (double z0 = -3.0; z0 < 3.0; z0 += 0.7) sum += sphere_bin_volume(R, yc, zc, y0, y0 + dy, z0, z0 + 0.7);
      EXPECT_NEAR(sum, V, 1e-6 * V);
    }
  }
}

}  // namespace
}  // namespace granflow::dem
