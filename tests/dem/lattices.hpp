#pragma once
// Particle arrangements with known coarse-grained values, for the measurement tests.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "granflow/dem/measurement_frame.hpp"

namespace granflow::dem::testing {

inline void add_particle(MeasurementFrame& f, Vec3 x, double d = 1.0, Vec3 v = {}) {
  f.position.push_back(x);
  f.velocity.push_back(v);
  f.diameter.push_back(d);
  f.mass.push_back(d * d * d);  // m = 1 for d = 1
}

// A hexagonal layer at height y with rows along x (spacing 1, rows √3/2 apart, alternate rows
// shifted by 1/2), shifted by (x0, z0); Lx must be a whole number of spacings.
inline MeasurementFrame hexagonal_layer(double length, int rows, double y, double x0, double z0) {
  MeasurementFrame f;
  f.length = length;
  f.width = rows * std::sqrt(3.0) / 2.0 + 2.0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < int(length); ++c)
      add_particle(f, {std::fmod(x0 + c + 0.5 * (r % 2) + length, length), y, z0 + r * std::sqrt(3.0) / 2.0 - 0.5 * f.width + 1.0});
  return f;
}

// Independent random positions in one layer (y within ±0.02), n particles over Lx × width.
inline MeasurementFrame random_layer(double length, double width, int n, double y, std::mt19937_64& rng) {
  MeasurementFrame f;
  f.length = length;
  f.width = width;
  std::uniform_real_distribution<double> ux(0.0, length), uz(-0.5 * width, 0.5 * width), uy(-0.02, 0.02);
  for (int i = 0; i < n; ++i) add_particle(f, {ux(rng), y + uy(rng), uz(rng)});
  return f;
}

// A hexagonal layer (as hexagonal_layer) with Gaussian thermal noise of standard deviation sigma
// on x and z.
inline MeasurementFrame noisy_hexagonal_layer(double length, int rows, double y, double sigma, std::mt19937_64& rng) {
  MeasurementFrame f = hexagonal_layer(length, rows, y, 0.0, 0.0);
  std::normal_distribution<double> noise(0.0, sigma);
  for (auto& x : f.position) x.x = std::fmod(x.x + noise(rng) + length, length), x.z += noise(rng);
  return f;
}

// Pushes overlapping discs of diameter 1 apart (x periodic, centres kept within |z| ≤ W/2 − 1/2)
// for `sweeps` sweeps; particles below `fixed` stay where they are.
inline void remove_overlaps(MeasurementFrame& f, std::size_t fixed, int sweeps) {
  const double L = f.length, zmax = 0.5 * f.width - 0.5;
  for (int s = 0; s < sweeps; ++s) {
    bool moved = false;
    for (std::size_t a = 0; a < f.size(); ++a)
      for (std::size_t b = a + 1; b < f.size(); ++b) {
        Vec3 &pa = f.position[a], &pb = f.position[b];
        double dx = pb.x - pa.x;
        dx -= L * std::round(dx / L);
        double dz = pb.z - pa.z, r = std::sqrt(dx * dx + dz * dz);
        if (r >= 1.0 || r == 0.0) continue;
        double push = (1.0 - r) / r;
        double wa = a < fixed ? 0.0 : (b < fixed ? 1.0 : 0.5), wb = 1.0 - wa;
        if (a < fixed && b < fixed) continue;
        pa.x -= wa * push * dx, pa.z -= wa * push * dz;
        pb.x += wb * push * dx, pb.z += wb * push * dz;
        moved = true;
      }
    for (std::size_t a = fixed; a < f.size(); ++a) {
      Vec3& p = f.position[a];
      p.x = std::fmod(std::fmod(p.x, L) + L, L);
      p.z = std::clamp(p.z, -zmax, zmax);
    }
    if (!moved) break;
  }
}

// A dense disordered layer: n random discs over Lx × width with their overlaps removed, then
// Gaussian thermal noise sigma on x and z (y within ±0.02 of the layer height).
inline MeasurementFrame disordered_dense_layer(double length, double width, int n, double y, double sigma,
                                               std::mt19937_64& rng) {
  MeasurementFrame f = random_layer(length, width, n, y, rng);
  remove_overlaps(f, 0, 60);
  std::normal_distribution<double> noise(0.0, sigma);
  for (auto& x : f.position) x.x = std::fmod(x.x + noise(rng) + length, length), x.z += noise(rng);
  return f;
}

// Strings along x: chains of touching discs (spacing 1 + |noise|) at heights z_c that lie
// `gap` (> the cut-off) apart, each chain shifted along x at random; sigma is the noise on z.
inline MeasurementFrame string_layer(double length, double width, double gap, double y, double sigma,
                                     std::mt19937_64& rng) {
  MeasurementFrame f;
  f.length = length;
  f.width = width;
  std::uniform_real_distribution<double> shift(0.0, length);
  std::normal_distribution<double> noise(0.0, sigma);
  for (double z = -0.5 * width + 0.5; z <= 0.5 * width - 0.5; z += gap) {
    double x0 = shift(rng);
    for (int c = 0; c < int(length); ++c)
      add_particle(f, {std::fmod(x0 + c + noise(rng) * 0.5 + length, length), y, z + noise(rng)});
  }
  return f;
}

// A disordered layer against a flat wall at z = −W/2: the wall layer is a row of touching discs
// at z = −W/2 + 1/2 (spacing 1, noise 0.1 d along x), the rest a dense disordered layer behind it.
inline MeasurementFrame disordered_layer_at_a_wall(double length, double width, int n, double y, double sigma,
                                                   std::mt19937_64& rng) {
  MeasurementFrame f;
  f.length = length;
  f.width = width;
  std::normal_distribution<double> noise(0.0, sigma);
  const double z_row = -0.5 * width + 0.5;
  std::normal_distribution<double> row_noise(0.0, 0.1);  // the wall row is layered, not a crystal
  for (int c = 0; c < int(length); ++c)
    add_particle(f, {std::fmod(c + row_noise(rng) + length, length), y, z_row + std::abs(noise(rng))});
  const std::size_t row = f.size();
  std::uniform_real_distribution<double> ux(0.0, length), uz(z_row + 1.0, 0.5 * width - 0.5);
  for (int i = 0; i < n; ++i) add_particle(f, {ux(rng), y, uz(rng)});
  remove_overlaps(f, row, 60);
  for (std::size_t a = row; a < f.size(); ++a)
    f.position[a].x = std::fmod(f.position[a].x + noise(rng) + length, length), f.position[a].z += noise(rng);
  return f;
}

}  // namespace granflow::dem::testing
