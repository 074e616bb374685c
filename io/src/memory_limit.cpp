#include "granflow/io/memory_limit.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "granflow/io/error.hpp"
#include "granflow/io/profile_fields.hpp"

namespace granflow::io {
namespace {

// A particle: ~33 doubles of state (x, v, ω, F, τ, the dashpot predictions, radius, masses,
// wall histories) = 264 B, the half Verlet list (~6 neighbours within 2 r_max + skin at
// φ ≈ 0.6, 40 B each) = 240 B, cell and sort arrays ~50 B: about 550 B; 1 KiB leaves room
// for the contact histories and the lists' growth between rebuilds.
constexpr double kBytesPerParticle = 1024.0;
// A base sphere: position, cell and its share of the base pair lists.
constexpr double kBytesPerBaseSphere = 256.0;
// A continuum cell: the unknowns and residuals of several fields, and the KLU factors of the
// 5-point Jacobian (AMD ordering: O(n log n) entries, ~25 per cell at 10^7 cells, 12 B each).
constexpr double kBytesPerContinuumCell = 1024.0;
constexpr double kSpheresPerVolume = 1.2;  // number density of a packed bed (φ = 0.63, d = 1)

}  // namespace

std::uint64_t dem_memory_bytes(const Scene& s) {
  const double area = s.channel.length * s.channel.width;
  const double particles = double(s.particles.count);
  const double base = area * (s.channel.base_thickness + 1.0) * kSpheresPerVolume;
  // The measured layer: all particles at a loose φ = 0.5, plus a diameter of margin.
  const double height = particles * (3.14159265358979323846 / 6.0) / (0.5 * area) + 1.0;
  const double bins = (s.channel.width / s.measure.bin_dz + 1.0) * (height / s.measure.bin_dy + 1.0);
  const double fine = (s.channel.width / s.measure.bin_dz + 1.0) * (height / s.measure.fine_dy + 1.0);
  const double fields = double(profile_field_names().size());
  // The accumulator's sums and squares, and one mean and spread per finished set.
  const double measurement = 8.0 * (bins * fields + fine) * (2.0 * double(s.run.sets) + 4.0);
  return static_cast<std::uint64_t>(
      std::min(1e19, particles * kBytesPerParticle + base * kBytesPerBaseSphere + measurement));
}

std::uint64_t continuum_memory_bytes(const Scene& s) {
  return static_cast<std::uint64_t>(double(s.continuum.ny) * double(s.continuum.nz) * kBytesPerContinuumCell);
}

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : UINT64_MAX;
}

void check_memory(const Scene& scene, const char* what, std::uint64_t bytes) {
  const std::uint64_t memory = physical_memory_bytes();
  if (bytes <= memory) return;
  char text[160];
  std::snprintf(text, sizeof text, ": %s needs about %.3g GB, more than this machine's %.3g GB of memory", what,
                double(bytes) / 1e9, double(memory) / 1e9);
  throw Error(scene.source + text + " (fewer particles, bins or grid cells)");
}

}  // namespace granflow::io
