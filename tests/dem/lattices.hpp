#pragma once
// Particle arrangements with known coarse-grained values, for the measurement tests.
#include <cmath>
#include <random>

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

}  // namespace granflow::dem::testing
