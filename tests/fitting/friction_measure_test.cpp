// The continuum friction measure of fitting/friction_measure.hpp on a profile built from a known
// anti-plane stress state: uniform φ, vx = a y + b z, and (σxy, σxz) = μ P_h ∇vx/|∇vx| with the
// hydrostatic P_h = ρp g cos β φ (H − y) — the closure of the continuum model. The measure must give
// back μ and I = |∇vx| d/√(P_h/ρp) to round-off (the midpoint rule of P_h and the differences of
// a linear vx are exact).
#include "granflow/fitting/friction_measure.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "granflow/fitting/profile_data.hpp"
#include "granflow/io/error.hpp"

namespace granflow::fitting {
namespace {

constexpr double kA = 0.8, kB = 0.15, kMu = 0.47, kPhi = 0.57;

io::Profiles anti_plane_profile() {
  io::Profiles p;
  p.scene = io::parse_scene("[channel]\nwidth = 6.0\ninclination_deg = 25.0\n", "anti_plane.toml");
  const Eigen::Index ny = 12, nz = 6;
  const double H = 12.0;
  p.y = Eigen::VectorXd::LinSpaced(ny, 0.5, H - 0.5);
  p.z = Eigen::VectorXd::LinSpaced(nz, -2.5, 2.5);
  const double weight = io::kParticleDensity * std::cos(io::inclination_rad(p.scene.channel));
  auto map = [&] { return io::SectionMap(ny, nz); };
  io::SectionMap phi = map(), vx = map(), shear = map(), sxy = map(), sxz = map(), q6 = map(), mu = map(), I = map();
  for (Eigen::Index i = 0; i < ny; ++i)
    for (Eigen::Index k = 0; k < nz; ++k) {
      const double P = weight * kPhi * (H - p.y[i]), grad = std::hypot(kA, kB);
      phi(i, k) = kPhi;
      vx(i, k) = kA * p.y[i] + kB * p.z[k];
      shear(i, k) = kA;
      sxy(i, k) = kMu * P * kA / grad;
      sxz(i, k) = kMu * P * kB / grad;
      q6(i, k) = 0.05;
      mu(i, k) = 0.6;  // the invariant |τ|/P: larger, as in a DEM flow
      I(i, k) = 0.3;
    }
  p.mean = {{"phi", phi}, {"vx", vx}, {"shear_rate", shear}, {"stress_xy", sxy}, {"stress_xz", sxz},
            {"q6", q6}, {"mu", mu}, {"inertial_number", I}};
  for (const auto& [name, m] : p.mean) p.std[name] = 0.01 * m.cwiseAbs();
  return p;
}

TEST(ContinuumMeasure, RecoversTheClosuresFrictionAndInertialNumber) {
  const io::Profiles p = anti_plane_profile();
  const ContinuumMeasure m = continuum_measure(p, "anti_plane.h5");
  const double weight = io::kParticleDensity * std::cos(io::inclination_rad(p.scene.channel));
  for (Eigen::Index i = 0; i < m.mu.rows(); ++i)
    for (Eigen::Index k = 0; k < m.mu.cols(); ++k) {
      const double P = weight * kPhi * (12.0 - p.y[i]);
      EXPECT_NEAR(m.mu(i, k), kMu, 1e-12) << i << " " << k;
      EXPECT_NEAR(m.I(i, k), std::hypot(kA, kB) / std::sqrt(P / io::kParticleDensity), 1e-12 * m.I(i, k));
      // 1 % stds of both components: δ|s| = √((sxy δsxy)² + (sxz δsxz)²)/|s| = 1 % · √(a⁴ + b⁴)/(a² + b²) |s|.
      const double a2 = kA * kA, b2 = kB * kB;
      EXPECT_NEAR(m.mu_std(i, k), 0.01 * kMu * std::sqrt(a2 * a2 + b2 * b2) / (a2 + b2), 1e-12);
    }
}

TEST(ContinuumMeasure, ProfileBinsUseItWhenAsked) {
  const io::Profiles p = anti_plane_profile();
  const FitData invariant = profile_bins(p, "anti_plane.h5");
  const FitData continuum = profile_bins(p, "anti_plane.h5", FrictionMeasure::continuum);
  ASSERT_EQ(invariant.size(), continuum.size());
  EXPECT_EQ(invariant[7].mu, 0.6);
  EXPECT_NEAR(continuum[7].mu, kMu, 1e-12);
  EXPECT_EQ(continuum[7].phi, kPhi);
}

TEST(ContinuumMeasure, MissingStressIsNamed) {
  io::Profiles p = anti_plane_profile();
  p.mean.erase("stress_xz");
  try {
    continuum_measure(p, "anti_plane.h5");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "anti_plane.h5: has no /mean/stress_xz and /std/stress_xz; the continuum friction measure needs phi, vx, "
              "shear_rate, stress_xy and stress_xz");
  }
}

TEST(ContinuumMeasure, NamesParseBothWays) {
  EXPECT_EQ(parse_friction_measure("continuum"), FrictionMeasure::continuum);
  EXPECT_EQ(friction_measure_name(parse_friction_measure("invariant")), "invariant");
  EXPECT_THROW(parse_friction_measure("deviatoric"), Error);
}

}  // namespace
}  // namespace granflow::fitting
