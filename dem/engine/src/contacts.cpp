#include "granflow/dem/contacts.hpp"

#include <cmath>

namespace granflow::dem {
namespace {

// At a sampling time the velocities are synchronous with the positions: they serve as both
// the mid-step and the predicted velocities of the law.
ContactForce evaluate(const ContactLaw& law, ContactGeometry g, double dt, const double* stored_shear) {
  g.px = g.vx, g.py = g.vy, g.pz = g.vz;
  g.qx = g.wx, g.qy = g.wy, g.qz = g.wz;
  double shear[3] = {0.0, 0.0, 0.0};
  if (stored_shear) shear[0] = stored_shear[0], shear[1] = stored_shear[1], shear[2] = stored_shear[2];
  return law.mu > 0.0 ? l3_contact_force<true>(law, g, dt, shear, false)
                      : l3_contact_force<false>(law, g, dt, shear, false);
}

}  // namespace

void for_each_contact(const Simulation& sim, const std::function<void(const Contact&)>& visit) {
  const ParticleState& s = sim.particles();
  const BumpyBase& base = sim.base();
  const NeighbourList& list = sim.neighbours();
  const Model& model = sim.model();
  const double Lx = model.length, half_width = 0.5 * model.width, dt = model.dt;
  if (list.pair_offset.size() != s.size() + 1) return;  // never stepped: no list yet
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double ri = s.radius[i], sqrt_mi = std::sqrt(s.mass[i]);
    for (std::int32_t a = list.pair_offset[i]; a < list.pair_offset[i + 1]; ++a) {
      const PairEntry& e = list.pairs[static_cast<std::size_t>(a)];
      const std::size_t j = static_cast<std::size_t>(e.j);
      ContactGeometry g;
      g.dx = s.x[i] - s.x[j] - e.image * Lx, g.dy = s.y[i] - s.y[j], g.dz = s.z[i] - s.z[j];
      g.rsq = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz;
      g.radsum = ri + s.radius[j];
      if (g.rsq >= g.radsum * g.radsum) continue;
      g.vx = s.vx[i] - s.vx[j], g.vy = s.vy[i] - s.vy[j], g.vz = s.vz[i] - s.vz[j];
      g.wx = ri * s.wx[i] + s.radius[j] * s.wx[j];
      g.wy = ri * s.wy[i] + s.radius[j] * s.wy[j];
      g.wz = ri * s.wz[i] + s.radius[j] * s.wz[j];
      g.sqrt_m_eff = e.sqrt_m_eff;
      const ContactForce f = evaluate(model.particle_law, g, dt, e.shear);
      visit({static_cast<std::int32_t>(i), PartnerKind::particle, e.j, {f.fx, f.fy, f.fz}, {-g.dx, -g.dy, -g.dz},
             g.radsum - std::sqrt(g.rsq)});
    }
    for (std::int32_t a = list.base_offset[i]; a < list.base_offset[i + 1]; ++a) {
      const BaseEntry& e = list.base_pairs[static_cast<std::size_t>(a)];
      const std::size_t k = static_cast<std::size_t>(e.k);
      ContactGeometry g;
      g.dx = s.x[i] - base.x[k] - e.image * Lx, g.dy = s.y[i] - base.y[k], g.dz = s.z[i] - base.z[k];
      g.rsq = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz;
      g.radsum = ri + base.radius;
      if (g.rsq >= g.radsum * g.radsum) continue;
      g.vx = s.vx[i], g.vy = s.vy[i], g.vz = s.vz[i];
      g.wx = ri * s.wx[i], g.wy = ri * s.wy[i], g.wz = ri * s.wz[i];
      g.sqrt_m_eff = sqrt_mi;
      const ContactForce f = evaluate(model.particle_law, g, dt, e.shear);
      visit({static_cast<std::int32_t>(i), PartnerKind::base, e.k, {f.fx, f.fy, f.fz}, {-g.dx, -g.dy, -g.dz},
             g.radsum - std::sqrt(g.rsq)});
    }
    for (int side = 0; side < 2; ++side) {
      const double h = side == 0 ? s.z[i] + half_width : half_width - s.z[i];
      if (h >= ri) continue;
      ContactGeometry g;
      g.dx = 0.0, g.dy = 0.0, g.dz = side == 0 ? h : -h;
      g.rsq = h * h;
      g.radsum = ri;
      g.vx = s.vx[i], g.vy = s.vy[i], g.vz = s.vz[i];
      g.wx = ri * s.wx[i], g.wy = ri * s.wy[i], g.wz = ri * s.wz[i];
      g.sqrt_m_eff = sqrt_mi;
      const std::vector<double>& history = side == 0 ? s.wall_lo_shear : s.wall_hi_shear;
      const ContactForce f = evaluate(model.wall_law, g, dt, history.empty() ? nullptr : &history[3 * i]);
      visit({static_cast<std::int32_t>(i), side == 0 ? PartnerKind::wall_lower : PartnerKind::wall_upper, -1,
             {f.fx, f.fy, f.fz}, {0.0, 0.0, -g.dz}, ri - h});
    }
  }
}

std::vector<Contact> active_contacts(const Simulation& sim) {
  std::vector<Contact> out;
  for_each_contact(sim, [&](const Contact& c) { out.push_back(c); });
  return out;
}

}  // namespace granflow::dem
