// The walls' effective friction of fitting/wall_friction.hpp on a profile with a known wall stress:
// uniform φ, σxz linear across the width with the wall value τw = c μpw P_h (so the linear
// extrapolation from the two wall columns is exact), vx sliding at the walls except near the base.
#include "granflow/fitting/wall_friction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace granflow::fitting {
namespace {

constexpr double kRatio = 0.85, kPhi = 0.55, kH = 20.0;

io::Profiles walled_profile(double wall_friction) {
  io::Profiles p;
  p.scene = io::parse_scene("[channel]\nwidth = 8.0\nwall_friction = " + std::to_string(wall_friction) + "\n", "walled.toml");
  const Eigen::Index ny = 20, nz = 8;
  p.y = Eigen::VectorXd::LinSpaced(ny, 0.5, kH - 0.5);
  p.z = Eigen::VectorXd::LinSpaced(nz, -3.5, 3.5);
  const double weight = io::kParticleDensity * std::cos(io::inclination_rad(p.scene.channel));
  io::SectionMap phi(ny, nz), vx(ny, nz), sxz(ny, nz);
  for (Eigen::Index i = 0; i < ny; ++i)
    for (Eigen::Index k = 0; k < nz; ++k) {
      const double P = weight * kPhi * (kH - p.y[i]);
      phi(i, k) = kPhi;
      vx(i, k) = p.y[i] < 5.0 ? 0.0 : p.y[i];  // a stuck layer at the base
      sxz(i, k) = -kRatio * wall_friction * P * p.z[k] / 4.0;  // τ = ∓ c μpw P_h at z = ±4
    }
  p.mean = {{"phi", phi}, {"vx", vx}, {"stress_xz", sxz}};
  return p;
}

TEST(WallFriction, RecoversTheRatioOnTheSlidingBins) {
  WallBins bins;
  bins.add(walled_profile(0.2), "walled.h5");
  // Rows with y ≥ 5 slide (vx ≥ 5 % of 19.5); the top row is within 1 d of the surface at 20.
  EXPECT_EQ(bins.wall_stress.size(), 2u * 14u);
  const WallFrictionRatio r = wall_friction_ratio(bins);
  EXPECT_NEAR(r.value, kRatio, 1e-12);
  EXPECT_NEAR(r.standard_error, 0.0, 1e-12);
  EXPECT_EQ(r.n_bins, 28u);
  EXPECT_EQ(r.n_contact_bins, 0u);
}

// A file with the walls' own tractions (/wall/mean/shear_stress) is measured by them, not by the
// extrapolated wall-column stress: here they say 0.7 on one wall and 0.9 on the other while σxz
// still says 0.85, and the ratio is their force-weighted mean 0.8.
TEST(WallFriction, TheWallContactsTractionsComeFirst) {
  io::Profiles p = walled_profile(0.2);
  const double weight = io::kParticleDensity * std::cos(io::inclination_rad(p.scene.channel));
  io::SectionMap shear(p.ny(), 2);
  for (Eigen::Index i = 0; i < Eigen::Index(p.ny()); ++i) {
    const double P = weight * kPhi * (kH - p.y[i]);
    shear(i, 0) = 0.7 * 0.2 * P;
    shear(i, 1) = 0.9 * 0.2 * P;
  }
  p.wall_mean = {{"shear_stress", shear}};
  WallBins bins;
  bins.add(p, "walled.h5");
  const WallFrictionRatio r = wall_friction_ratio(bins);
  EXPECT_EQ(r.n_bins, 28u);
  EXPECT_EQ(r.n_contact_bins, 28u);
  EXPECT_NEAR(r.value, 0.8, 1e-12);
  // per-bin ratios 0.7 and 0.9, 14 each: standard deviation 0.1 · √(28/27), over √28
  EXPECT_NEAR(r.standard_error, 0.1 * std::sqrt(28.0 / 27.0) / std::sqrt(28.0), 1e-12);
}

TEST(WallFriction, FrictionlessWallsAddNothing) {
  WallBins bins;
  bins.add(walled_profile(1e-4), "walled.h5");
  EXPECT_TRUE(bins.wall_stress.empty());
  EXPECT_EQ(wall_friction_ratio(bins).n_bins, 0u);
  EXPECT_EQ(wall_friction_ratio(bins).value, 1.0);
}

}  // namespace
}  // namespace granflow::fitting
