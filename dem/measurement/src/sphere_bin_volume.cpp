#include "granflow/dem/sphere_bin_volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace granflow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ∫_{s0}^{s1} (R² − s²) ds
double cap_polynomial(double R, double s0, double s1) {
  return R * R * (s1 - s0) - (s1 * s1 * s1 - s0 * s0 * s0) / 3.0;
}

// 16-point Gauss–Legendre nodes and weights on [−1, 1] (positive half; symmetric).
constexpr std::array<double, 8> kNodes = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                                          0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                          0.9445750230732326, 0.9894009349916499};
constexpr std::array<double, 8> kWeights = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                            0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                            0.0622535239386479, 0.0271524594117541};

// ∫_{s0}^{s1} S(ρ(s), t) ds for the part where |t| < ρ(s), i.e. |s| < s* = √(R² − t²), using
// s = s* sin θ: ds = s* cos θ dθ, ρ² − t² = s*² cos² θ, asin(t/ρ) = atan2(t, s* cos θ).
double cut_disc_integral(double R, double t, double s0, double s1) {
  double s_star = std::sqrt(std::max(R * R - t * t, 0.0));
  if (s_star == 0.0 || s1 <= s0) return 0.0;
  double theta0 = std::asin(std::clamp(s0 / s_star, -1.0, 1.0));
  double theta1 = std::asin(std::clamp(s1 / s_star, -1.0, 1.0));
  // Composite rule: the integrand varies on the scale |t|/s* near θ = ±π/2 when t is small.
  constexpr int kPanels = 2;
  double h = (theta1 - theta0) / kPanels, sum = 0.0;
  for (int p = 0; p < kPanels; ++p) {
    double mid = theta0 + (p + 0.5) * h, half = 0.5 * h;
    for (std::size_t k = 0; k < kNodes.size(); ++k) {
      for (double sign : {-1.0, 1.0}) {
        double theta = mid + sign * half * kNodes[k];
        double c = s_star * std::cos(theta);             // √(ρ² − t²)
        double rho2 = t * t + c * c;                     // ρ²
        double area = rho2 * (0.5 * kPi + std::atan2(t, c)) + t * c;  // S(ρ, t)
        sum += kWeights[k] * half * area * c;            // ds = s* cos θ dθ
      }
    }
  }
  return sum;
}

// ∫ over y in [y0, y1] of S(ρ(y), t): the sphere's volume below the plane z = zc + t in the slab.
double volume_below(double R, double yc, double t, double y0, double y1) {
  double s0 = std::max(y0 - yc, -R), s1 = std::min(y1 - yc, R);
  if (s1 <= s0) return 0.0;
  if (t >= R) return kPi * cap_polynomial(R, s0, s1);
  if (t <= -R) return 0.0;
  double s_star = std::sqrt(R * R - t * t);
  // Outside |s| < s* the disc lies entirely below (t > 0) or above (t < 0) the plane.
  double outside = 0.0;
  if (t > 0.0) {
    if (s0 < -s_star) outside += kPi * cap_polynomial(R, s0, std::min(s1, -s_star));
    if (s1 > s_star) outside += kPi * cap_polynomial(R, std::max(s0, s_star), s1);
  }
  double inside = cut_disc_integral(R, t, std::max(s0, -s_star), std::min(s1, s_star));
  return outside + inside;
}

}  // namespace

double sphere_slab_volume(double radius, double yc, double y0, double y1) {
  double s0 = std::max(y0 - yc, -radius), s1 = std::min(y1 - yc, radius);
  return s1 > s0 ? kPi * cap_polynomial(radius, s0, s1) : 0.0;
}

double sphere_bin_volume(double radius, double yc, double zc, double y0, double y1, double z0, double z1) {
  if (z1 <= zc - radius || z0 >= zc + radius || y1 <= yc - radius || y0 >= yc + radius) return 0.0;
  if (z0 <= zc - radius && z1 >= zc + radius) return sphere_slab_volume(radius, yc, y0, y1);
  return volume_below(radius, yc, z1 - zc, y0, y1) - volume_below(radius, yc, z0 - zc, y0, y1);
}

}  // namespace granflow::dem
