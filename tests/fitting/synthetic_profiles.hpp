#pragma once
// A synthetic profiles file in the DEM format (io::Profiles, every field of the profile format):
// a 30 × 10 cross-section (bins 1 × 1, y = 0.5 … 29.5, z = −4.5 … 4.5) with
//   y < 3       a fixed bed, I = 1e-5 (not flowing), q6 = 0.6
//   3 < y < 24  flowing, I rising with height and towards the walls, μ and φ exactly the
//               q6-weighted rheology `truth()` at the bin's q6:
//                 |z| ≥ 3.5 and 5 < y < 18: ordered, q6 = 0.97        (4 × 13 = 52 bins)
//                 |z| ≤ 1.5:                disordered, q6 = 0.05     (4 × 20 = 80 bins)
//                 elsewhere:                partially ordered, 0.5   (68 flowing bins)
//   y > 24      empty: φ = 0 and NaN I, μ, q6 (what the DEM writes above the free surface).
// With the default rules: 60 undefined, 30 not flowing, 0 near the base, 10 near the surface
// (the y = 23.5 row: the surface, where φ falls to half, is at y ≈ 23.95).
#include <cmath>
#include <limits>

#include "granflow/fitting/rheology.hpp"
#include "granflow/io/profile_fields.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::fitting::testing {

inline Rheology synthetic_truth() {
  return Rheology{{0.05, 0.38, 0.73, 0.38, 0.59, 0.18, 1.18}, {0.97, 0.33, 0.56, 0.38, 0.67, 0.08, 1.18}};
}

inline io::Profiles synthetic_profiles(bool with_q6 = true) {
  const Rheology truth = synthetic_truth();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  io::Profiles p;
  p.scene = io::parse_scene("[channel]\nwall_friction = 0.15\n", "synthetic.toml");
  const Eigen::Index ny = 30, nz = 10;
  p.y = Eigen::VectorXd::LinSpaced(ny, 0.5, 29.5);
  p.z = Eigen::VectorXd::LinSpaced(nz, -4.5, 4.5);
  for (const std::string& name : io::profile_field_names()) {
    if (name == "number_density") continue;
    p.mean[name] = io::SectionMap::Zero(ny, nz);
    p.std[name] = io::SectionMap::Zero(ny, nz);
  }
  for (Eigen::Index i = 0; i < ny; ++i)
    for (Eigen::Index k = 0; k < nz; ++k) {
      const double y = p.y[i], z = p.z[k];
      double I, q6;
      if (y > 24) {
        for (const char* f : {"inertial_number", "mu", "q6"}) p.mean[f](i, k) = p.std[f](i, k) = nan;
        p.mean["phi"](i, k) = 0.0, p.std["phi"](i, k) = nan;
        continue;
      }
      if (y < 3) {
        I = 1e-5, q6 = 0.6;
      } else {
        I = 0.02 + 0.03 * (y - 3.5) + 0.01 * std::abs(z);
        q6 = std::abs(z) >= 3.5 && y > 5 && y < 18 ? 0.97 : std::abs(z) <= 1.5 ? 0.05 : 0.5;
      }
      p.mean["inertial_number"](i, k) = I, p.std["inertial_number"](i, k) = 0.1 * I;
      p.mean["q6"](i, k) = q6, p.std["q6"](i, k) = 0.01;
      p.mean["mu"](i, k) = truth.mu(I, q6), p.std["mu"](i, k) = 0.01;
      p.mean["phi"](i, k) = truth.phi(I, q6), p.std["phi"](i, k) = 0.004;
    }
  if (!with_q6) p.mean.erase("q6"), p.std.erase("q6");
  p.fine_y = Eigen::VectorXd::LinSpaced(600, 0.025, 29.975);
  p.fine_number_density = io::SectionMap::Constant(600, nz, 1.1);
  p.measurement["steady_state_time"] = 500.0;
  p.provenance.version = "synthetic";
  p.provenance.command_line = "synthetic_profiles()";
  return p;
}

}  // namespace granflow::fitting::testing
