#include "granflow/dem/simulation_frame.hpp"

#include "granflow/dem/contacts.hpp"

namespace granflow::dem {

void fill_frame(const Simulation& sim, bool with_contacts, MeasurementFrame& frame) {
  const ParticleState& s = sim.particles();
  const std::size_t n = s.size();
  frame.time = sim.time();
  frame.length = sim.model().length;
  frame.width = sim.model().width;
  frame.position.resize(n);
  frame.velocity.resize(n);
  frame.diameter.resize(n);
  frame.mass.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    frame.position[i] = {s.x[i], s.y[i], s.z[i]};
    frame.velocity[i] = {s.vx[i], s.vy[i], s.vz[i]};
    frame.diameter[i] = 2.0 * s.radius[i];
    frame.mass[i] = s.mass[i];
  }
  frame.contacts.clear();
  if (!with_contacts) return;
  for_each_contact(sim, [&](const Contact& c) {
    const Vec3 centre{s.x[c.i], s.y[c.i], s.z[c.i]};
    // The engine's branch runs from i to its partner; the measurements use x_i − x_partner.
    frame.contacts.push_back({{c.force[0], c.force[1], c.force[2]},
                              {-c.branch[0], -c.branch[1], -c.branch[2]},
                              centre,
                              c.kind == PartnerKind::particle,
                              c.kind == PartnerKind::wall_lower || c.kind == PartnerKind::wall_upper});
  });
}

}  // namespace granflow::dem
