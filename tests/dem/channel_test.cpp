// The channel scene end to end: static load on the base, containment in a flow, periodic wrap.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_models.hpp"
#include "granflow/dem/contacts.hpp"
#include "granflow/dem/settling.hpp"

namespace granflow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

io::Scene small_channel(std::int64_t count, double wall_friction) {
  io::Scene scene;
  scene.channel.length = 8.0;
  scene.channel.width = 5.0;
  scene.channel.wall_friction = wall_friction;
  scene.particles.count = count;
  scene.run.seed = 4;
  return scene;
}

TEST(StaticBed, BaseCarriesTheWeightWithFrictionlessWalls) {
  Simulation sim = Simulation::channel(small_channel(200, 0.0), 1);
  SettleOptions at_rest;  // settle until at rest: kinetic energy below 1e-6 m g d per particle
  at_rest.kinetic_energy_per_particle = 1e-6;
  at_rest.relax_time = 2.0;
  settle_untilted(sim, at_rest);
  double weight = 0.0;
  for (double m : sim.particles().mass) weight += m;  // g = 1
  // Average the base's normal (y) reaction over every step of 1 time unit. The momentum
  // balance F_base − W = dP_y/dt makes the average exact up to ΔP_y/T, and the bed is at rest;
  // the frictionless walls push along z only, so they carry none of the weight.
  double sum = 0.0;
  int samples = 0;
  for (int k = 0; k < 10000; ++k) {
    sim.step(1);
    double load = 0.0;
    for_each_contact(sim, [&](const Contact& c) {
      if (c.kind == PartnerKind::base) load += c.force[1];
    });
    sum += load;
    ++samples;
  }
  EXPECT_NEAR(sum / samples, weight, 0.005 * weight);
}

TEST(Flow, NoParticlePassesASidewallOrTheBase) {
  Simulation sim = Simulation::channel(small_channel(300, 0.5), 1);
  SettleOptions quick;
  quick.max_time = 10.0;
  settle_untilted(sim, quick);
  sim.set_gravity(gravity_at_inclination(28.0 * kPi / 180.0));
  const double half_width = 0.5 * sim.model().width;
  double worst_wall_overlap = 0.0, lowest = 1e9;
  for (int n = 0; n < 10000; ++n) {
    sim.step();
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      worst_wall_overlap = std::max(worst_wall_overlap, std::fabs(p.z[i]) + p.radius[i] - half_width);
      lowest = std::min(lowest, p.y[i]);
    }
  }
  // Wall overlaps stay elastic-small (kn δ ~ the load of a column: δ ~ 1e-3 d), far from a
  // passage (δ = d). Centres may sink into the dimples between the base's top spheres (centres
  // at y ≤ 0) by a fraction of a radius, never to the slice's middle (a passage needs y < −1.2).
  EXPECT_LT(worst_wall_overlap, 0.01);
  EXPECT_GT(lowest, -0.6);
  // It flowed: the mean downslope velocity grew.
  EXPECT_GT(sim.flow_rate(), 0.0);
}

// An oblique collision of two fast spheres (drift 30 d per time unit, so the list is rebuilt
// every ~30 steps, several times during the 50-step contact) that happens across x = Lx: the
// rebuilds re-sort the particles (swapping the pair's order in the half list) and wrap x, and
// the contact must keep its tangential history through all of it. References: the same
// collision away from the boundary, and with a skin so large that no rebuild falls inside the
// contact. An oblique impact's spin comes from the tangential spring, so a lost or sign-flipped
// history would change the outgoing spin at O(1).
TEST(PeriodicWrap, AContactCrossingTheBoundaryKeepsItsHistory) {
  struct Outcome {
    std::array<double, 6> values;
    std::int64_t builds;
  };
  auto collide = [](double x0, double skin) {
    Model model = testing::l3_model(0.88, 0.5, 0.0, 12.0, 6.0);
    model.skin = skin;
    ParticleState s;
    s.add(0, x0, 0.0, 0.0, 1.0, io::kParticleDensity);
    s.add(1, x0 + 0.97, 0.3, 0.0, 1.0, io::kParticleDensity);  // touches after ~160 steps
    s.vx[0] = 30.5, s.vx[1] = 29.5;
    Simulation sim(model, std::move(s), {});
    sim.step(400);
    const auto& p = sim.particles();
    const std::size_t a = p.id[0] == 0 ? 0 : 1, b = 1 - a;
    return Outcome{{p.vx[b] - p.vx[a], p.vy[b] - p.vy[a], p.wz[a], p.wz[b], p.x[a], p.x[b]}, sim.neighbours().builds};
  };
  const Outcome wrapped = collide(11.2, 0.2), inside = collide(5.2, 0.2), reference = collide(5.2, 2.0);
  EXPECT_GT(wrapped.builds, 10);
  EXPECT_LE(reference.builds, 2);
  // The collision happened and spun the spheres up.
  EXPECT_GT(std::fabs(reference.values[2]), 0.1);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(wrapped.values[k], reference.values[k], 1e-9) << "component " << k;
    EXPECT_NEAR(inside.values[k], reference.values[k], 1e-9) << "component " << k;
  }
  // The wrapped run's particles are back inside [0, Lx) after crossing.
  EXPECT_LT(wrapped.values[4], 12.0);
  EXPECT_LT(wrapped.values[5], 12.0);
}

}  // namespace
}  // namespace granflow::dem
