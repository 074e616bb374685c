#pragma once
// The one definition of granflow's local rheology (docs/physics.md "Rheology"; Jop, Forterre &
// Pouliquen 2006; Mandal & Khakhar, Table I). Templated on the scalar types; the fit's residuals
// (fitting/src/law_residuals.hpp) restate the laws with their derivatives, tested equal to these.
#include <cmath>
#include <optional>

#include "granflow/fitting/lateral_stress_ratio.hpp"

namespace granflow::fitting {

// The six parameters of one state (ordered or disordered) and the mean order q̄6 it was fitted at.
struct RheologyParameters {
  double q6 = 0.0;       // q̄6 of the bins the parameters were fitted to
  double mu_s = 0.0;     // static friction coefficient
  double mu_m = 0.0;     // limiting friction coefficient at large I
  double I0 = 0.0;       // inertial number scale of μ(I)
  double phi_max = 0.0;  // volume fraction at I → 0
  double a = 0.0;        // φ(I) = φmax − a I^b
  double b = 0.0;
};

// The laws take the inertial number and the parameters as separate scalar types and return the
// type of the expression: all double (the continuum solver) give a double, double data with
// automatic-differentiation parameters give their type.

// μ(I) = μs + (μm − μs) / (1 + I0/I)  [written as (μm − μs) I / (I + I0), finite at I = 0]
template <class T, class P>
auto friction_coefficient(const T& I, const P& mu_s, const P& mu_m, const P& I0) {
  return mu_s + (mu_m - mu_s) * I / (I + I0);
}

// φ(I) = φmax − a I^b
template <class T, class P>
auto volume_fraction(const T& I, const P& phi_max, const P& a, const P& b) {
  using std::pow;
  return phi_max - a * pow(I, b);
}

// The inverse of μ(I) on μs ≤ μ < μm: I = I0 (μ − μs) / (μm − μ). For μ = tan β and no walls this
// is Iβ of the Bagnold profile.
inline double inertial_number_for_friction(double mu, const RheologyParameters& p) {
  return p.I0 * (mu - p.mu_s) / (p.mu_m - mu);
}

// The q6-weighted rheology: each parameter linear in q6 between the disordered and ordered sets,
// p(q6) = p_dis + (q6 − q̄6,dis)/(q̄6,ord − q̄6,dis) · (p_ord − p_dis).
struct Rheology {
  RheologyParameters disordered;
  RheologyParameters ordered;
  // The bulk's lateral stress ratio K*(I, q6) = −σzz/P, interpolated with the same weight; absent
  // in files fitted before it (the sidewalls then use the constant ratio).
  std::optional<LateralStressRatio> lateral_stress_ratio;

  // The interpolation weight w(q6) = (q6 − q̄6,dis)/(q̄6,ord − q̄6,dis); not clamped, so q6 outside
  // [q̄6,dis, q̄6,ord] extrapolates linearly as the paper's model does.
  template <class T>
  T order_weight(const T& q6) const {
    return (q6 - disordered.q6) / (ordered.q6 - disordered.q6);
  }

  RheologyParameters at(double q6) const {
    double w = order_weight(q6);
    auto lerp = [w](double dis, double ord) { return dis + w * (ord - dis); };
    return RheologyParameters{q6,
                              lerp(disordered.mu_s, ordered.mu_s),
                              lerp(disordered.mu_m, ordered.mu_m),
                              lerp(disordered.I0, ordered.I0),
                              lerp(disordered.phi_max, ordered.phi_max),
                              lerp(disordered.a, ordered.a),
                              lerp(disordered.b, ordered.b)};
  }

  template <class T>
  T mu(const T& I, double q6) const {
    RheologyParameters p = at(q6);
    return friction_coefficient(I, p.mu_s, p.mu_m, p.I0);
  }

  template <class T>
  T phi(const T& I, double q6) const {
    RheologyParameters p = at(q6);
    return volume_fraction(I, p.phi_max, p.a, p.b);
  }
};

}  // namespace granflow::fitting
