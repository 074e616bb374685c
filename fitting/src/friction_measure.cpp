#include "granflow/fitting/friction_measure.hpp"

#include <cmath>
#include <limits>

#include "granflow/io/error.hpp"

namespace granflow::fitting {

FrictionMeasure parse_friction_measure(const std::string& name) {
  if (name == "invariant") return FrictionMeasure::invariant;
  if (name == "continuum") return FrictionMeasure::continuum;
  throw Error("unknown friction measure '" + name + "' (choose invariant or continuum)");
}

std::string friction_measure_name(FrictionMeasure measure) {
  return measure == FrictionMeasure::invariant ? "invariant" : "continuum";
}

io::SectionMap hydrostatic_pressure(const io::Profiles& p) {
  const Eigen::Index ny = Eigen::Index(p.ny()), nz = Eigen::Index(p.nz());
  const double dy = ny > 1 ? p.y[1] - p.y[0] : p.scene.measure.bin_dy;
  const double weight = io::kParticleDensity * std::cos(io::inclination_rad(p.scene.channel));
  const io::SectionMap& phi = p.mean.at("phi");
  io::SectionMap P(ny, nz);
  for (Eigen::Index k = 0; k < nz; ++k) {
    double above = 0.0;  // Σ φ Δy over the bins above i
    for (Eigen::Index i = ny - 1; i >= 0; --i) {
      const double grains = std::isfinite(phi(i, k)) ? phi(i, k) : 0.0;
      P(i, k) = weight * (0.5 * grains * dy + above);  // P_h = ρp g cos β (½ φ_i + Σ_{j>i} φ_j) Δy
      above += grains * dy;
    }
  }
  return P;
}

ContinuumMeasure continuum_measure(const io::Profiles& p, const std::string& source) {
  for (const char* name : {"phi", "vx", "shear_rate", "stress_xy", "stress_xz"})
    if (!p.mean.count(name) || !p.std.count(name))
      throw Error(source + ": has no /mean/" + std::string(name) + " and /std/" + name +
                  "; the continuum friction measure needs phi, vx, shear_rate, stress_xy and stress_xz");
  const Eigen::Index ny = Eigen::Index(p.ny()), nz = Eigen::Index(p.nz());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double dz = nz > 1 ? p.z[1] - p.z[0] : p.scene.measure.bin_dz;
  const io::SectionMap P_h = hydrostatic_pressure(p);
  const io::SectionMap& vx = p.mean.at("vx");
  const io::SectionMap& sxy = p.mean.at("stress_xy");
  const io::SectionMap& sxz = p.mean.at("stress_xz");
  const io::SectionMap& sxy_std = p.std.at("stress_xy");
  const io::SectionMap& sxz_std = p.std.at("stress_xz");
  ContinuumMeasure m{io::SectionMap::Constant(ny, nz, nan), io::SectionMap::Constant(ny, nz, nan),
                     io::SectionMap::Constant(ny, nz, nan)};
  for (Eigen::Index k = 0; k < nz; ++k) {
    for (Eigen::Index i = 0; i < ny; ++i) {
      const double P = P_h(i, k);
      // ∂z vx: central inside, one-sided in the wall columns.
      const Eigen::Index lo = std::max<Eigen::Index>(k - 1, 0), hi = std::min<Eigen::Index>(k + 1, nz - 1);
      const double dvx_dz = hi > lo ? (vx(i, hi) - vx(i, lo)) / (double(hi - lo) * dz) : 0.0;
      const double dvx_dy = p.mean.at("shear_rate")(i, k);
      const double shear_rate = std::hypot(dvx_dy, dvx_dz);
      const double tau = std::hypot(sxy(i, k), sxz(i, k));
      if (!(P > 0.0) || !std::isfinite(shear_rate) || !std::isfinite(tau)) continue;
      m.mu(i, k) = tau / P;
      m.I(i, k) = shear_rate * p.scene.particles.diameter / std::sqrt(P / io::kParticleDensity);
      // δ|s| = √((sxy δsxy)² + (sxz δsxz)²) / |s|
      m.mu_std(i, k) = tau > 0.0 ? std::hypot(sxy(i, k) * sxy_std(i, k), sxz(i, k) * sxz_std(i, k)) / (tau * P) : nan;
    }
  }
  return m;
}

}  // namespace granflow::fitting
