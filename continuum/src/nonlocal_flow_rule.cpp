#include "granflow/continuum/nonlocal_flow_rule.hpp"

#include <cmath>
#include <sstream>

#include "granflow/io/error.hpp"

namespace granflow::continuum {

NonlocalFriction excess_friction(double I, double D, const LocalRheology& law) {
  NonlocalFriction f;
  const double mu_s = law.mu(0.0);
  if (D > 0.0 && D * mu_s >= I) {  // below yield: μ = I/D
    f.mu = I / D;
    f.slope = 1.0 / D;
    return f;
  }
  // h(J) = J + D μ(J) − I, increasing where 1 + D μ'(J) > 0. Bracket: D > 0 gives h(0) < 0 ≤ h(I);
  // D < 0 gives h(I) < 0, and the upper end is found by doubling.
  auto h = [&](double J, double& mu, double& slope) {
    law.mu(J, mu, slope);
    return J + D * mu - I;
  };
  double lo = D > 0.0 ? 0.0 : I, hi = D > 0.0 ? I : I - D * law.p.mu_m;
  double mu = 0.0, slope = 0.0;
  for (int doubling = 0; D < 0.0 && h(hi, mu, slope) <= 0.0; ++doubling) {
    if (doubling == 60) {
      std::ostringstream s;
      s << "nonlocal fluidity: the fluidity deficit " << D << " (in units of I) leaves no rate for the inertial number "
        << I << " (the flow rule I = J + D mu(J) has no root)";
      throw Error(s.str(), ErrorKind::no_solution);
    }
    lo = hi;
    hi = 2.0 * hi + 1.0;
  }
  // Safeguarded Newton: a step that leaves the bracket is a bisection.
  const double tolerance = 1e-15 * (I + std::abs(D) * law.p.mu_m);
  double J = 0.5 * (lo + hi);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double r = h(J, mu, slope);
    if (std::abs(r) <= tolerance || hi - lo <= 1e-15 * hi) break;
    (r > 0.0 ? hi : lo) = J;
    const double step = r / (1.0 + D * slope);
    const double next = J - step;
    J = std::isfinite(next) && next > lo && next < hi ? next : 0.5 * (lo + hi);
  }
  h(J, mu, slope);
  f.mu = mu;
  f.slope = slope / (1.0 + D * slope);  // dJ/dI = 1/(1 + D μ'(J))
  return f;
}

}  // namespace granflow::continuum
