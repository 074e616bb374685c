#pragma once
// The active contacts of a simulation, for measurements (stress, coordination, base load).
//
// At a sampling time (between steps, e.g. in Simulation::advance's sample hook):
//   particles: sim.particles() — x, y, z, vx, vy, vz, wx, wy, wz, radius (d = 2 radius), mass,
//              id, as plain arrays indexed 0 … N−1 (storage order; id is the permanent number).
//              x is periodic with length sim.model().length and may lie up to skin/2 outside
//              [0, Lx) between neighbour rebuilds: wrap it if you bin by x.
//   base:      sim.base() — fixed spheres x, y, z with one radius.
//   contacts:  for_each_contact(sim, callback) or active_contacts(sim), below.
// Each touching contact is reported once. For a particle pair (i, j) the force is the one on
// i; the force on j is its opposite and j's branch vector is the opposite of i's. The force is
// the L3 law evaluated on the current positions, velocities and stored tangential history
// (the same function the time step uses, without advancing the history), so it includes the
// normal and tangential dashpots at the current (full-step) velocities.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "granflow/dem/simulation.hpp"

namespace granflow::dem {

enum class PartnerKind { particle, base, wall_lower, wall_upper };

struct Contact {
  std::int32_t i = 0;                  // particle index into sim.particles()
  PartnerKind kind = PartnerKind::particle;
  std::int32_t j = -1;                 // partner particle index, base sphere index, or −1 (wall)
  std::array<double, 3> force{};       // force on i
  // From i's centre to the partner's centre (its periodic image nearest i) for particles and
  // base spheres; to the contact point on the plane for a sidewall.
  std::array<double, 3> branch{};
  double overlap = 0.0;                // δ
};

void for_each_contact(const Simulation& sim, const std::function<void(const Contact&)>& visit);
std::vector<Contact> active_contacts(const Simulation& sim);

}  // namespace granflow::dem
