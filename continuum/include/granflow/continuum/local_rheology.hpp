#pragma once
// The local rheology at one point of the section, as the continuum solver evaluates it: μ(I) and
// φ(I) of fitting/rheology.hpp (the one definition) at the point's q6, with the point where the
// local model stops being a dense-flow law made explicit.
//
// μ(I) < μm for every I, so a stress ratio |τ|/P ≥ μm(q6) has no local solution, and as |τ|/P
// approaches μm, I runs away and φ(I) = φmax − a I^b falls below any dense volume fraction. We
// call I_floor the inertial number at which φ(I_floor) = φ_floor (and at most the I where μ has
// covered 99 % of μm − μs): beyond it the local model has broken down. To let the solver find out
// where and by how much, the law is continued past I_floor by
//   μ(I) = μ(I_floor) + μ'(I_floor) (I − I_floor),     φ(I) = φ_floor,
// which is increasing and unbounded, so every stress ratio has a solution. An answer that uses the
// continuation is the well-posed *extension* ([continuum] breakdown = "extend"); by default the
// solver reports the breakdown instead of returning it.
#include <algorithm>
#include <cmath>

#include "granflow/fitting/rheology.hpp"

namespace granflow::continuum {

struct LocalRheology {
  fitting::RheologyParameters p;
  double phi_floor = 0.0;
  double I_floor = 0.0;  // where the continuation starts

  static LocalRheology from_parameters(const fitting::RheologyParameters& p, double phi_floor) {
    LocalRheology law;
    law.p = p;
    law.phi_floor = phi_floor;
    // φmax − a I^b = φ_floor  →  I = ((φmax − φ_floor)/a)^(1/b)
    double I_phi = p.a > 0.0 && p.phi_max > phi_floor ? std::pow((p.phi_max - phi_floor) / p.a, 1.0 / p.b)
                                                       : (p.phi_max > phi_floor ? HUGE_VAL : 0.0);
    // μ = μs + 0.99 (μm − μs) at I = 99 I0
    law.I_floor = std::min(I_phi, 99.0 * p.I0);
    return law;
  }
  static LocalRheology at(const fitting::Rheology& rheology, double q6, double phi_floor) {
    return from_parameters(rheology.at(q6), phi_floor);
  }
  // The law on a face between two points: the parameters are linear in q6, so their mean is the
  // law at the mean q6.
  static LocalRheology between(const LocalRheology& a, const LocalRheology& b) {
    auto mid = [](double x, double y) { return 0.5 * (x + y); };
    fitting::RheologyParameters p{mid(a.p.q6, b.p.q6),      mid(a.p.mu_s, b.p.mu_s), mid(a.p.mu_m, b.p.mu_m),
                                  mid(a.p.I0, b.p.I0),      mid(a.p.phi_max, b.p.phi_max),
                                  mid(a.p.a, b.p.a),        mid(a.p.b, b.p.b)};
    return from_parameters(p, a.phi_floor);
  }

  // μ and dμ/dI; dμ/dI = (μm − μs) I0 / (I + I0)²
  void mu(double I, double& value, double& slope) const {
    double Ic = std::min(I, I_floor);
    double m = fitting::friction_coefficient(Ic, p.mu_s, p.mu_m, p.I0);
    double dm = (p.mu_m - p.mu_s) * p.I0 / ((Ic + p.I0) * (Ic + p.I0));
    value = I <= I_floor ? m : m + dm * (I - I_floor);
    slope = dm;
  }
  double mu(double I) const {
    double m, dm;
    mu(I, m, dm);
    return m;
  }
  double phi(double I) const {
    return I <= I_floor ? fitting::volume_fraction(I, p.phi_max, p.a, p.b) : phi_floor;
  }
};

}  // namespace granflow::continuum
