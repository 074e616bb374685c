#pragma once
// Contact law "L3" of Silbert et al. (2001), the Hookean spring-dashpot with tangential history
// (LAMMPS: pair gran/hooke/history, fix wall/gran hooke/history).
//
//   F_n = kn δ n − γn m_eff v_n                       (normal spring-dashpot)
//   F_t = −kt Δs − γt m_eff v_t,  |F_t| ≤ μ |F_n|     (tangential spring with history, Coulomb)
//
// δ the overlap, n the unit normal from the partner to particle i, v_n and v_t the normal and
// tangential parts of the relative velocity of the contact point, Δs the tangential displacement
// accumulated over the life of the contact. While sliding, Δs is truncated so that the spring
// alone carries the Coulomb force; Δs is projected back into the tangent plane every step as the
// contact rotates.
//
// Restitution → damping (derived for each pair's effective mass m_eff = m_i m_j/(m_i + m_j), and
// m_eff = m_i against a wall or a fixed base particle). The overlap obeys
//   δ'' + γn δ' + ω0² δ = 0,  ω0² = kn/m_eff,
// with δ(0) = 0, δ'(0) = v0 > 0. Underdamped: δ(t) = (v0/ω) e^{−γn t/2} sin(ωt), ω² = ω0² − γn²/4.
// The contact ends when δ returns to zero, at the collision time t_c = π/ω, with
//   δ'(t_c) = −v0 e^{−γn π/(2ω)},  so  e = exp(−π γn / (2ω)).
// Solving for γn with ω² = ω0² − γn²/4:  ln e = −π γn/(2ω)  ⇒  γn² = 4 ω² ln²e/π², and then
//   ω² = ω0² / (1 + ln²e/π²),   γn = 2 ω0 (−ln e) / √(π² + ln²e),   t_c = π/ω = √(π² + ln²e)/ω0.
// The damping coefficient multiplying v_n is therefore
//   γn m_eff = a_n √(kn m_eff),   a_n = 2 (−ln e)/√(π² + ln²e)          (restitution_damping_factor)
// (kn = 2e5, e = 0.88, m_eff = 1/2: γn = 51.4, the paper's "γn = 50 gives e ≈ 0.88").
// The tangential dashpot is γt = gamma_t_over_gamma_n · γn (Silbert's γt = γn/2 by default).
//
// Time levels (velocity Verlet, simulation.hpp): the slip that advances Δs over a step is the
// mid-step relative velocity (the one that moved the positions), while the dashpots use the
// velocity predicted at the end of the step, v* = v(t+dt/2) + (dt/2) F(t)/m. Using the mid-step
// velocity in the dashpot too (as LAMMPS does) lags the damping by dt/2, a first-order error:
// measured e = 0.491 for e = 0.5 at dt = 1e-4 (−1.8 %); with v* it is 0.4975 (−0.5 %, what is
// left being the dashpot's jump at the first and last step of a contact).
#include <cmath>

namespace granflow::dem {

// a_n of the comment above: γn m_eff = a_n √(kn m_eff) gives restitution e (0 < e ≤ 1).
inline double restitution_damping_factor(double e) {
  const double log_e = std::log(e);
  constexpr double pi = 3.14159265358979323846;
  return -2.0 * log_e / std::sqrt(pi * pi + log_e * log_e);
}

// γn (per unit effective mass) for restitution e, stiffness kn and effective mass m_eff.
inline double gamma_n_for_restitution(double e, double kn, double m_eff) {
  return restitution_damping_factor(e) * std::sqrt(kn / m_eff);
}

// The analytic collision time t_c = √(π² + ln²e) / ω0, ω0 = √(kn/m_eff).
inline double collision_time(double e, double kn, double m_eff) {
  constexpr double pi = 3.14159265358979323846;
  const double log_e = std::log(e);
  return std::sqrt(pi * pi + log_e * log_e) / std::sqrt(kn / m_eff);
}

// The parameters of one kind of contact (particle-particle, or particle-wall with μpw).
struct ContactLaw {
  double kn = 2e5;
  double kt = 2e5 * 2.0 / 7.0;
  double damping_factor = 0.0;        // a_n: γn m_eff = a_n √(kn m_eff)
  double gamma_t_over_gamma_n = 0.5;  // γt/γn
  double mu = 0.5;                    // Coulomb friction coefficient
};

// Relative kinematics of one contact, all seen from particle i.
struct ContactGeometry {
  double dx, dy, dz;      // x_i − x_partner (for a wall: from the contact point's foot to x_i)
  double rsq;             // dx² + dy² + dz²
  double radsum;          // r_i + r_j (r_i for a wall)
  double vx, vy, vz;      // v_i − v_j at mid-step (advances the history)
  double wx, wy, wz;      // r_i ω_i + r_j ω_j at mid-step (lever-arm-weighted angular velocities)
  double px, py, pz;      // v_i − v_j predicted at the end of the step (for the dashpots)
  double qx, qy, qz;      // r_i ω_i + r_j ω_j predicted at the end of the step
  double sqrt_m_eff;      // √m_eff, m_eff the effective mass
};

// The force on i (f) and n × F_t (t): the torque on i is −r_i (n × F_t), on j −r_j (n × F_t).
struct ContactForce {
  double fx, fy, fz;
  double tx, ty, tz;
};

// Evaluates L3 for a touching contact (rsq < radsum²). shear is Δs: on entry the history of the
// previous step; when update_history it is advanced by the tangential slip over dt, rotated into
// the tangent plane and truncated while sliding. kFriction = false skips the tangential part
// (a frictionless contact keeps no history). The one definition of the law: the force loop,
// the contact reports and the tests all call it.
template <bool kFriction>
inline ContactForce l3_contact_force(const ContactLaw& law, const ContactGeometry& g, double dt,
                                     double* shear, bool update_history) {
  const double r = std::sqrt(g.rsq);
  const double rinv = 1.0 / r;
  const double nx = g.dx * rinv, ny = g.dy * rinv, nz = g.dz * rinv;
  // Normal relative velocity (v·n) n: negative v·n means approaching.
  const double vn = g.px * nx + g.py * ny + g.pz * nz;
  const double c_n = law.damping_factor * std::sqrt(law.kn) * g.sqrt_m_eff;  // γn m_eff = a_n √(kn m_eff)
  // F_n = kn δ n − γn m_eff (v·n) n
  const double fn = law.kn * (g.radsum - r) - c_n * vn;
  ContactForce out{fn * nx, fn * ny, fn * nz, 0.0, 0.0, 0.0};
  if constexpr (kFriction) {
    // Tangential velocity of the contact point: v_t = v − (v·n) n + n × (r_i ω_i + r_j ω_j),
    // at mid-step (slip) and at the end of the step (dashpot).
    double sx = shear[0], sy = shear[1], sz = shear[2];
    if (update_history) {
      const double vm = g.vx * nx + g.vy * ny + g.vz * nz;
      sx += (g.vx - vm * nx + (ny * g.wz - nz * g.wy)) * dt;
      sy += (g.vy - vm * ny + (nz * g.wx - nx * g.wz)) * dt;
      sz += (g.vz - vm * nz + (nx * g.wy - ny * g.wx)) * dt;
    }
    const double vtx = g.px - vn * nx + (ny * g.qz - nz * g.qy);
    const double vty = g.py - vn * ny + (nz * g.qx - nx * g.qz);
    const double vtz = g.pz - vn * nz + (nx * g.qy - ny * g.qx);
    // Keep Δs in the tangent plane: Δs ← Δs − (Δs·n) n.
    const double sn = sx * nx + sy * ny + sz * nz;
    sx -= sn * nx;
    sy -= sn * ny;
    sz -= sn * nz;
    const double c_t = law.gamma_t_over_gamma_n * c_n;  // γt m_eff
    // F_t = −kt Δs − γt m_eff v_t
    double ftx = -(law.kt * sx + c_t * vtx);
    double fty = -(law.kt * sy + c_t * vty);
    double ftz = -(law.kt * sz + c_t * vtz);
    const double ft_sq = ftx * ftx + fty * fty + ftz * ftz;
    const double ft_max = law.mu * std::fabs(fn);
    if (ft_sq > ft_max * ft_max) {
      // Sliding: |F_t| = μ|F_n|, and Δs truncated so that −kt Δs − γt m_eff v_t is that force.
      const double scale = ft_max / std::sqrt(ft_sq);
      ftx *= scale;
      fty *= scale;
      ftz *= scale;
      const double kt_inv = 1.0 / law.kt;
      sx = -(ftx + c_t * vtx) * kt_inv;
      sy = -(fty + c_t * vty) * kt_inv;
      sz = -(ftz + c_t * vtz) * kt_inv;
    }
    if (update_history) {
      shear[0] = sx;
      shear[1] = sy;
      shear[2] = sz;
    }
    out.fx += ftx;
    out.fy += fty;
    out.fz += ftz;
    out.tx = ny * ftz - nz * fty;
    out.ty = nz * ftx - nx * ftz;
    out.tz = nx * fty - ny * ftx;
  }
  return out;
}

}  // namespace granflow::dem
