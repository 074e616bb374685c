#include "granflow/continuum/height_from_particle_count.hpp"

#include <numbers>

namespace granflow::continuum {

double total_particle_volume(std::int64_t count, double diameter, double polydispersity) {
  // N (π/6) d³ (1 + p²)
  return static_cast<double>(count) * std::numbers::pi / 6.0 * diameter * diameter * diameter *
         (1.0 + polydispersity * polydispersity);
}

}  // namespace granflow::continuum
