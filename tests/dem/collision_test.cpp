// Head-on collisions against the analytic linear spring-dashpot: restitution e and collision
// time t_c = √(π² + ln²e)/√(kn/m_eff) (contact_law.hpp), for a free pair (m_eff = m/2), a
// sidewall and a fixed base sphere (m_eff = m).
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_models.hpp"
#include "granflow/dem/contact_law.hpp"

namespace granflow::dem {
namespace {

struct Measured {
  double restitution;
  double contact_time;
};

// Runs until the contact is over and measures e = −(relative normal velocity after)/(before)
// and the contact time from the zero crossings of the overlap (interpolated linearly between
// steps, so the step size does not quantise the time).
template <class Overlap, class NormalVelocity>
Measured collide(Simulation& sim, Overlap overlap, NormalVelocity normal_velocity) {
  const double v_before = normal_velocity(sim);
  double previous = overlap(sim), t_start = -1.0, t_end = -1.0;
  for (int n = 0; n < 20000 && t_end < 0.0; ++n) {
    const double t0 = sim.time();
    sim.step();
    const double now = overlap(sim);
    if (previous <= 0.0 && now > 0.0) t_start = t0 + (sim.time() - t0) * (-previous) / (now - previous);
    if (previous > 0.0 && now <= 0.0) t_end = t0 + (sim.time() - t0) * previous / (previous - now);
    previous = now;
  }
  EXPECT_GT(t_start, 0.0);
  EXPECT_GT(t_end, t_start);
  sim.step(10);
  return {-normal_velocity(sim) / v_before, t_end - t_start};
}

// Start gaps are generic fractions of a step's travel: a contact that begins exactly on a step
// (overlap exactly zero there) misses one step of the dashpot, a measure-zero case.
ParticleState two_spheres() {
  ParticleState s;
  s.add(0, 4.0 + 0.37e-4, 0.0, 0.0, 1.0, io::kParticleDensity);
  s.add(1, 6.0, 0.0, 0.0, 1.0, io::kParticleDensity);
  s.vx[0] = 0.5, s.vx[1] = -0.5;
  return s;
}

class PairCollision : public ::testing::TestWithParam<double> {};

TEST_P(PairCollision, RestitutionAndCollisionTimeMatchTheLinearSpringDashpot) {
  const double e = GetParam();
  Simulation sim(testing::l3_model(e, 0.5, 0.0), two_spheres(), {});
  const auto& p = sim.particles();
  auto overlap = [&](const Simulation&) { return 1.0 - std::fabs(p.x[1] - p.x[0]); };
  auto approach = [&](const Simulation&) { return p.vx[0] - p.vx[1]; };
  const Measured m = collide(sim, overlap, approach);
  // The required bound is 1 %; the scheme's error is −0.5 % at e = 0.5 and −0.1 % at e = 0.88
  // (contact_law.hpp), the time's O((ω0 dt)²) ≈ 0.4 %.
  EXPECT_NEAR(m.restitution, e, 0.01 * e);
  EXPECT_NEAR(m.contact_time, collision_time(e, 2e5, 0.5), 0.02 * collision_time(e, 2e5, 0.5));
  // Head-on and frictionless in effect: no spin, no sideways motion.
  EXPECT_EQ(p.wy[0], 0.0);
  EXPECT_EQ(p.vy[0], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Restitution, PairCollision, ::testing::Values(0.88, 0.5));

TEST(WallCollision, RestitutionIsTheSceneValueForTheParticleMass) {
  for (double e : {0.88, 0.5}) {
    ParticleState s;
    s.add(0, 5.0, 0.0, -4.0 - 0.37e-4, 1.0, io::kParticleDensity);
    s.vz[0] = -1.0;
    Simulation sim(testing::l3_model(e, 0.5, 0.5), std::move(s), {});
    const auto& p = sim.particles();
    auto overlap = [&](const Simulation&) { return 0.5 - (p.z[0] + 5.0); };
    auto approach = [&](const Simulation&) { return -p.vz[0]; };
    const Measured m = collide(sim, overlap, approach);
    EXPECT_NEAR(m.restitution, e, 0.01 * e);
    EXPECT_NEAR(m.contact_time, collision_time(e, 2e5, 1.0), 0.02 * collision_time(e, 2e5, 1.0));
  }
}

TEST(BaseCollision, AFixedBaseSphereActsAsInfiniteMass) {
  const double e = 0.88;
  ParticleState s;
  s.add(0, 5.0, 2.0 - 0.37e-4, 0.0, 1.0, io::kParticleDensity);
  s.vy[0] = -1.0;
  BumpyBase base;
  base.x = {5.0}, base.y = {0.0}, base.z = {0.0};
  Simulation sim(testing::l3_model(e, 0.5, 0.0), std::move(s), std::move(base));
  const auto& p = sim.particles();
  auto overlap = [&](const Simulation&) { return 1.0 - p.y[0]; };
  auto approach = [&](const Simulation&) { return -p.vy[0]; };
  const Measured m = collide(sim, overlap, approach);
  EXPECT_NEAR(m.restitution, e, 0.01 * e);
  EXPECT_NEAR(m.contact_time, collision_time(e, 2e5, 1.0), 0.02 * collision_time(e, 2e5, 1.0));
}

TEST(ContactLaw, DampingReproducesThePapersGammaN) {
  // docs/physics.md: γn = 50 gives e ≈ 0.88 for m_eff = 1/2; the exact inverse gives γn = 51.4.
  EXPECT_NEAR(gamma_n_for_restitution(0.88, 2e5, 0.5), 51.4, 0.1);
  // e = 1: no damping.
  EXPECT_EQ(restitution_damping_factor(1.0), 0.0);
}

TEST(ContactLaw, CoulombLimitTruncatesTheHistory) {
  ContactLaw law;
  law.damping_factor = restitution_damping_factor(0.88);
  ContactGeometry g{};
  g.dx = 0.99, g.rsq = 0.99 * 0.99, g.radsum = 1.0, g.sqrt_m_eff = std::sqrt(0.5);
  g.vy = g.py = 1.0;  // sliding fast along y
  double shear[3] = {0.0, 0.5, 0.0};
  const ContactForce f = l3_contact_force<true>(law, g, 1e-4, shear, true);
  const double fn = std::fabs(f.fx);
  const double ft = std::hypot(f.fy, f.fz);
  EXPECT_NEAR(ft, law.mu * fn, 1e-9 * fn);
  // The truncated history alone reproduces the limited force: −kt Δs − γt m_eff v_t = F_t.
  const double c_t = law.gamma_t_over_gamma_n * law.damping_factor * std::sqrt(law.kn * 0.5);
  EXPECT_NEAR(-(law.kt * shear[1] + c_t * g.vy), f.fy, 1e-9 * fn);
  EXPECT_EQ(shear[0], 0.0);  // stays in the tangent plane (normal along x)
}

}  // namespace
}  // namespace granflow::dem
