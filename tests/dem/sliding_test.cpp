// A sphere launched along a frictional sidewall: Coulomb sliding, then rolling without slip.
// Rigid-body analysis (solid sphere, I = 2/5 m r²): while sliding, F_t = −μ m g, so
// dv/dt = −μ g and r dω/dt = (5/2) μ g; slip stops at t* = 2 v0/(7 μ g) with v = (5/7) v0 = ω r.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem_test_models.hpp"

namespace granflow::dem {
namespace {

TEST(Sliding, CoulombDecelerationThenRollingWithoutSlip) {
  const double mu = 0.3, v0 = 2.0, g = 1.0;
  Model model = testing::l3_model(0.88, 0.5, mu);
  model.gravity = {0.0, 0.0, -g};  // towards the lower sidewall z = −5
  ParticleState s;
  s.add(0, 5.0, 0.0, -4.5 - 1.0 / 2e5, 1.0, io::kParticleDensity);  // resting overlap m g/kn
  s.vx[0] = v0;
  Simulation sim(model, std::move(s), {});
  const auto& p = sim.particles();
  const double m = p.mass[0], r = p.radius[0];
  const double t_star = 2.0 * v0 / (7.0 * mu * g);

  std::vector<double> t, v;
  double worst_ratio = 0.0;
  while (sim.time() < t_star + 1.0) {
    sim.step();
    // The applied force minus gravity is the wall's: normal along z, tangential in x–y.
    const double fn = std::fabs(p.fz[0] - m * model.gravity[2]);
    const double ft = std::hypot(p.fx[0], p.fy[0]);
    worst_ratio = std::max(worst_ratio, ft / (mu * fn));
    if (sim.time() > 0.2 * t_star && sim.time() < 0.8 * t_star) t.push_back(sim.time()), v.push_back(p.vx[0]);
  }
  // |F_t| ≤ μ|F_n| at every step (to round-off).
  EXPECT_LE(worst_ratio, 1.0 + 1e-12);
  // Least-squares slope of v(t) over the sliding phase: −μ g within 2 %.
  double st = 0, sv = 0, stt = 0, stv = 0;
  const double n = static_cast<double>(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) st += t[k], sv += v[k], stt += t[k] * t[k], stv += t[k] * v[k];
  const double slope = (n * stv - st * sv) / (n * stt - st * st);
  EXPECT_NEAR(-slope, mu * g, 0.02 * mu * g);
  // Rolling on the plane below it, the contact point is at rest: v_x = ω_y r, and v = 5/7 v0.
  // (The tangential spring holds a small elastic tangential displacement, not a slip.)
  EXPECT_NEAR(p.vx[0], 5.0 / 7.0 * v0, 0.01 * v0);
  EXPECT_NEAR(p.wy[0] * r, p.vx[0], 1e-3 * p.vx[0]);
}

}  // namespace
}  // namespace granflow::dem
