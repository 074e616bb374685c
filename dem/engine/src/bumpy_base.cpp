// The bumpy base: jam a periodic box of mono-sized soft spheres by uniaxial compression with
// FIRE energy minimisation, then cut a slice (see bumpy_base.hpp for the method).
#include "granflow/dem/bumpy_base.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Soft spheres of unit diameter in a triply periodic box, with a Verlet list for the minimiser.
struct SoftPacking {
  std::array<double, 3> box{};            // Lx, H, Lz
  std::vector<double> pos;                // 3 per sphere
  std::vector<std::int32_t> pair_i, pair_j;
  std::vector<double> pair_shift;         // 3 per pair: the periodic image, fixed until a rebuild
  std::vector<double> pos_at_build;
  double skin = 0.3;

  std::size_t size() const { return pos.size() / 3; }

  double minimum_image(double d, int axis) const {
    const double L = box[static_cast<std::size_t>(axis)];
    return d - L * std::round(d / L);
  }

  void build_pairs() {
    const double cutoff = 1.0 + skin;
    std::array<int, 3> n{};
    for (int a = 0; a < 3; ++a) {
      if (box[static_cast<std::size_t>(a)] <= 2.0 * cutoff)
        throw Error("bumpy base: the periodic bed is too small (" + std::to_string(box[static_cast<std::size_t>(a)]) +
                    " d) along axis " + std::to_string(a));
      n[static_cast<std::size_t>(a)] = std::max(1, static_cast<int>(box[static_cast<std::size_t>(a)] / cutoff));
    }
    const std::size_t count = size();
    std::vector<int> cell(count);
    const int ncell = n[0] * n[1] * n[2];
    std::vector<std::int32_t> start(static_cast<std::size_t>(ncell) + 1, 0), sorted(count);
    auto cell_of = [&](std::size_t i, int a) {
      const double L = box[static_cast<std::size_t>(a)];
      double u = pos[3 * i + static_cast<std::size_t>(a)] / L;
      u -= std::floor(u);
      return std::min(n[static_cast<std::size_t>(a)] - 1, static_cast<int>(u * n[static_cast<std::size_t>(a)]));
    };
    for (std::size_t i = 0; i < count; ++i) {
      cell[i] = (cell_of(i, 1) * n[2] + cell_of(i, 2)) * n[0] + cell_of(i, 0);
      ++start[static_cast<std::size_t>(cell[i]) + 1];
    }
    for (int c = 0; c < ncell; ++c) start[static_cast<std::size_t>(c) + 1] += start[static_cast<std::size_t>(c)];
    std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < count; ++i) sorted[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell[i])]++)] = static_cast<std::int32_t>(i);
    pair_i.clear();
    pair_j.clear();
    pair_shift.clear();
    const double cut_sq = cutoff * cutoff;
    for (int cy = 0; cy < n[1]; ++cy)
      for (int cz = 0; cz < n[2]; ++cz)
        for (int cx = 0; cx < n[0]; ++cx) {
          const int c = (cy * n[2] + cz) * n[0] + cx;
          // The distinct neighbour cells (fewer than 27 when an axis has fewer than 3 cells).
          std::vector<int> around;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz)
              for (int dx = -1; dx <= 1; ++dx) {
                const int ny = (cy + dy + n[1]) % n[1], nz = (cz + dz + n[2]) % n[2], nx = (cx + dx + n[0]) % n[0];
                around.push_back((ny * n[2] + nz) * n[0] + nx);
              }
          std::sort(around.begin(), around.end());
          around.erase(std::unique(around.begin(), around.end()), around.end());
          for (std::int32_t a = start[static_cast<std::size_t>(c)]; a < start[static_cast<std::size_t>(c) + 1]; ++a) {
            const std::int32_t i = sorted[static_cast<std::size_t>(a)];
            for (int o : around)
              for (std::int32_t b = start[static_cast<std::size_t>(o)]; b < start[static_cast<std::size_t>(o) + 1]; ++b) {
                const std::int32_t j = sorted[static_cast<std::size_t>(b)];
                if (j <= i) continue;
                double r2 = 0.0, shift[3];
                for (int k = 0; k < 3; ++k) {
                  const double raw = pos[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(k)] -
                                     pos[3 * static_cast<std::size_t>(j) + static_cast<std::size_t>(k)];
                  const double d = minimum_image(raw, k);
                  shift[k] = raw - d;
                  r2 += d * d;
                }
                if (r2 < cut_sq) {
                  pair_i.push_back(i), pair_j.push_back(j);
                  pair_shift.insert(pair_shift.end(), shift, shift + 3);
                }
              }
          }
        }
    pos_at_build = pos;
  }

  bool moved_too_far() const {
    double max_sq = 0.0;
    for (std::size_t i = 0; i < size(); ++i) {
      double r2 = 0.0;
      for (std::size_t k = 0; k < 3; ++k) {
        const double d = pos[3 * i + k] - pos_at_build[3 * i + k];
        r2 += d * d;
      }
      max_sq = std::max(max_sq, r2);
    }
    return max_sq > 0.25 * skin * skin;
  }

  // U = Σ ½ δ² (δ = 1 − r for r < 1) and its forces −∂U/∂x.
  double energy_and_forces(std::vector<double>& force) const {
    std::fill(force.begin(), force.end(), 0.0);
    double energy = 0.0;
    for (std::size_t p = 0; p < pair_i.size(); ++p) {
      const std::size_t i = static_cast<std::size_t>(pair_i[p]), j = static_cast<std::size_t>(pair_j[p]);
      double d[3], r2 = 0.0;
      for (std::size_t k = 0; k < 3; ++k) {
        d[k] = pos[3 * i + k] - pos[3 * j + k] - pair_shift[3 * p + k];
        r2 += d[k] * d[k];
      }
      if (r2 >= 1.0) continue;
      const double r = std::sqrt(r2), delta = 1.0 - r;
      energy += 0.5 * delta * delta;
      for (std::size_t k = 0; k < 3; ++k) {
        const double f = delta * d[k] / r;
        force[3 * i + k] += f;
        force[3 * j + k] -= f;
      }
    }
    return energy;
  }
};

// FIRE minimisation (Bitzek et al. 2006). Returns true if the packing relaxed to zero energy
// (E/N < 1e-16: no overlaps), false if it is jammed: a finite energy that stopped falling
// (under 1 % in 2000 iterations), or one still not relaxed after 10⁴ iterations (the slow
// relaxation within ~0.005 of the jamming point, counted as jammed).
bool relaxes(SoftPacking& s) {
  const std::size_t n3 = s.pos.size();
  std::vector<double> v(n3, 0.0), f(n3, 0.0);
  const double count = static_cast<double>(s.size());
  double dt = 0.05, alpha = 0.1;
  int steps_since_negative = 0;
  s.build_pairs();
  double energy = s.energy_and_forces(f);
  double energy_at_check = energy;
  for (int iteration = 1; iteration <= 10000; ++iteration) {
    if (energy / count < 1e-16) return true;
    if (iteration % 2000 == 0) {
      if (energy > 0.99 * energy_at_check) return false;
      energy_at_check = energy;
    }
    // FIRE: mix the velocity towards the force while the power is positive, else stop.
    double power = 0.0, v_norm = 0.0, f_norm = 0.0;
    for (std::size_t k = 0; k < n3; ++k) {
      power += f[k] * v[k];
      v_norm += v[k] * v[k];
      f_norm += f[k] * f[k];
    }
    v_norm = std::sqrt(v_norm);
    f_norm = std::sqrt(f_norm);
    if (power > 0.0) {
      const double mix = f_norm > 0.0 ? alpha * v_norm / f_norm : 0.0;
      for (std::size_t k = 0; k < n3; ++k) v[k] = (1.0 - alpha) * v[k] + mix * f[k];
      if (++steps_since_negative > 5) {
        dt = std::min(1.1 * dt, 0.2);
        alpha *= 0.99;
      }
    } else {
      std::fill(v.begin(), v.end(), 0.0);
      steps_since_negative = 0;
      dt *= 0.5;
      alpha = 0.1;
    }
    // Semi-implicit Euler with unit masses.
    for (std::size_t k = 0; k < n3; ++k) {
      v[k] += dt * f[k];
      s.pos[k] += dt * v[k];
    }
    if (s.moved_too_far()) s.build_pairs();
    energy = s.energy_and_forces(f);
  }
  return false;
}

}  // namespace

BumpyBase make_bumpy_base(double Lx, double Lz, double thickness, double d, std::mt19937_64& rng) {
  if (!(Lx > 0.0 && Lz > 0.0 && thickness > 0.0 && d > 0.0))
    throw Error("bumpy base: length, width, thickness and diameter must be positive");
  // Work in units of d. The jammed bed is about thickness + 3 d tall, so that its periodic
  // height is well above the 2–3 d over which a packing's correlations decay.
  const double lx = Lx / d, lz = Lz / d, t = thickness / d;
  const double target_height = std::max(4.0, t + 3.0);
  const auto count = static_cast<std::size_t>(std::lround(0.64 * lx * lz * target_height / (kPi / 6.0)));
  const double sphere_volume = static_cast<double>(count) * kPi / 6.0;

  SoftPacking s;
  double phi = 0.40;
  s.box = {lx, sphere_volume / (phi * lx * lz), lz};
  s.pos.resize(3 * count);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t k = 0; k < 3; ++k) s.pos[3 * i + k] = unit(rng) * s.box[k];
  relaxes(s);

  // Compress along y in steps of Δφ; a step that jams is undone and halved, down to 0.005.
  double step = 0.02;
  while (step > 0.004) {
    const std::vector<double> before = s.pos;
    const double height_before = s.box[1];
    const double next_phi = phi + step;
    const double new_height = sphere_volume / (next_phi * lx * lz);
    for (std::size_t i = 0; i < count; ++i) s.pos[3 * i + 1] *= new_height / height_before;
    s.box[1] = new_height;
    if (relaxes(s)) {
      phi = next_phi;
    } else {
      s.pos = before;
      s.box[1] = height_before;
      step *= 0.5;
    }
  }

  BumpyBase base;
  base.radius = 0.5 * d;
  base.bed_packing_fraction = phi;
  const double height = s.box[1];
  const double y_lo = 0.5 * (height - t);
  for (std::size_t i = 0; i < count; ++i) {
    double y = s.pos[3 * i + 1] - height * std::floor(s.pos[3 * i + 1] / height);
    if (y < y_lo || y > y_lo + t) continue;
    double x = s.pos[3 * i] - lx * std::floor(s.pos[3 * i] / lx);
    double z = s.pos[3 * i + 2] - lz * std::floor(s.pos[3 * i + 2] / lz);
    base.x.push_back(x * d);
    base.y.push_back((y - y_lo - t) * d);
    base.z.push_back((z - 0.5 * lz) * d);
  }
  base.slice_packing_fraction = static_cast<double>(base.size()) * kPi / 6.0 / (lx * t * lz);
  return base;
}

}  // namespace granflow::dem
