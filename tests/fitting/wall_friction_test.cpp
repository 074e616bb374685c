// The walls' effective friction of fitting/wall_friction.hpp on a profile with a known wall stress:
// uniform φ, σxz linear across the width with the wall value τw = c μpw P_h (so the linear
// extrapolation from the two wall columns is exact), vx sliding at the walls except near the base.
#include "granflow/fitting/wall_friction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/error.hpp"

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

// The sliding fraction f = Σ|τw| / Σ μpw σw: with σzz = −K P_h in the wall columns (K = 0.9)
// and τw = 0.85 μpw P_h, f = 0.85/0.9; without σzz no bin has a σw, and f is not measured.
TEST(WallFriction, SlidingFractionOnTheWallsNormalStress) {
  io::Profiles p = walled_profile(0.2);
  const double weight = io::kParticleDensity * std::cos(io::inclination_rad(p.scene.channel));
  io::SectionMap szz(p.ny(), p.nz());
  for (Eigen::Index i = 0; i < Eigen::Index(p.ny()); ++i) szz.row(i).setConstant(-0.9 * weight * kPhi * (kH - p.y[i]));
  WallBins without;
  without.add(p, "walled.h5");
  EXPECT_EQ(wall_sliding_fraction(without).n_bins, 0u);
  p.mean["stress_zz"] = szz;
  WallBins bins;
  bins.add(p, "walled.h5");
  const WallFrictionRatio f = wall_sliding_fraction(bins);
  EXPECT_EQ(f.n_bins, 28u);
  EXPECT_NEAR(f.value, kRatio / 0.9, 1e-12);
  // c_w is unchanged by the normal stress
  EXPECT_NEAR(wall_friction_ratio(bins).value, kRatio, 1e-12);
}

// The rheology file's wall_lateral_stress section: written and read back, and what it is checked for.
TEST(WallFriction, LateralStressSectionRoundTrips) {
  RheologyFile file;
  file.rheology.disordered = {0.08, 0.33, 0.75, 0.44, 0.59, 0.2, 1.1};
  file.rheology.ordered = {0.96, 0.2, 0.6, 0.4, 0.62, 0.1, 1.2};
  LateralStressRatio law;
  law.k = {0.82, -0.11, 1.14, -0.97};
  law.covariance = Eigen::Matrix4d::Identity() * 1e-4;
  law.I_min = 0.05, law.I_max = 0.7, law.n_bins = 300, law.rms = 0.03;
  file.rheology.lateral_stress_ratio = law;
  WallFrictionRatio f;
  f.value = 0.97, f.standard_error = 0.01, f.n_bins = 32;
  file.wall_sliding_fraction = f;
  const std::string text = rheology_to_json(file);
  const RheologyFile back = parse_rheology(text, "back.json");
  ASSERT_TRUE(back.rheology.lateral_stress_ratio && back.wall_sliding_fraction);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(back.rheology.lateral_stress_ratio->k[k], law.k[k]);
  EXPECT_EQ(back.rheology.lateral_stress_ratio->covariance, law.covariance);
  EXPECT_EQ(back.rheology.lateral_stress_ratio->I_max, 0.7);
  EXPECT_EQ(back.wall_sliding_fraction->value, 0.97);
  // The wall friction each law gives the continuum, and the refusal without the section.
  io::Scene scene = io::parse_scene("[channel]\nwall_friction = 0.2\n[continuum]\nwall_law = \"lateral_stress\"\n");
  EXPECT_DOUBLE_EQ(continuum_scene(back, scene).channel.wall_friction, 0.97 * 0.2);
  RheologyFile older = back;
  older.rheology.lateral_stress_ratio.reset();
  older.wall_sliding_fraction.reset();
  older.source = "older.json";
  EXPECT_THROW(continuum_scene(older, scene), Error);
  // A section without its sliding fraction, or with a reversed I range, is refused naming the key.
  std::string no_fraction = text;
  no_fraction.replace(no_fraction.find("\"sliding_fraction\""), 18, "\"sliding_fractio\"");
  try {
    parse_rheology(no_fraction, "cut.json");
    FAIL() << "a section without sliding_fraction was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("wall_lateral_stress.sliding_fraction"), std::string::npos) << e.what();
  }
  for (const auto& [from, to, key] :
       {std::tuple<std::string, std::string, std::string>{"\"linear_I_q6\"", "\"quadratic\"", "wall_lateral_stress.form"},
        {"0.05,", "0.9,", "wall_lateral_stress.I_range"},
        {"\"value\": 0.97", "\"value\": -0.97", "wall_lateral_stress.sliding_fraction.value"}}) {
    std::string bad = text;
    ASSERT_NE(bad.find(from), std::string::npos) << from;
    bad.replace(bad.find(from), from.size(), to);
    try {
      parse_rheology(bad, "bad.json");
      FAIL() << "accepted " << to;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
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
