// The two outer fixed points of a prediction, in a whole validation (the solve at the fitted wall
// ratio, at its ± one standard error and at the DEM's own wall friction), on rheologies whose
// plain iterations crawl: the
// height from the particle count (H = F(H), secant steps; prediction.cpp next_height) and φ(I)
// with the pressure (Anderson-accelerated; continuation.cpp solve_level). The rheologies are fits
// of the shipped profiles with the long μpw = 0.15 run's ordered steady state added
// (docs/findings.md, "The ordered steady state in the fit"); on the ordered bed the plain height
// iteration contracted by 0.74 per step and ran out of its 50 steps, and on the μpw = 0.01 scene
// the plain φ update contracted by 0.91 and ran out of its 50 updates. Each solve now settles: the
// validation has every flow rate, the prediction is a flowing state whose height holds the
// particle volume (the mass balance to 1e-8).
#include <gtest/gtest.h>

#include <cmath>

#include "granflow/continuum/height_from_particle_count.hpp"
#include "granflow/continuum/prediction.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/pipeline/validation_run.hpp"

namespace granflow::continuum {
namespace {

fitting::RheologyFile fit_of(const fitting::RheologyParameters& disordered, const fitting::RheologyParameters& ordered) {
  fitting::RheologyFile file;
  file.measure = fitting::FrictionMeasure::continuum;
  file.rheology.disordered = disordered;
  file.rheology.ordered = ordered;
  file.wall_friction_ratio = fitting::WallFrictionRatio{0.98984, 0.023568, 65, 33};
  return file;
}

void expect_settled(const std::string& profile, const fitting::RheologyFile& file) {
  const io::Profiles p = io::read_profiles(GRANFLOW_SOURCE_DATA "/" + profile);
  const pipeline::ValidationRun v = pipeline::validate_profiles(p, file, profile);
  EXPECT_TRUE(std::isfinite(v.flow_rate_wall_error)) << profile << ": the ± wall-ratio solves";
  EXPECT_TRUE(std::isfinite(v.flow_rate_error_own_wall)) << profile << ": the solve at the DEM's own μw";
  const Prediction& r = v.prediction;
  const io::Scene scene = fitting::continuum_scene(file, p.scene);
  ASSERT_EQ(r.outcome, Outcome::flowing) << profile;
  EXPECT_TRUE(std::isfinite(r.flow_rate) && r.flow_rate > 0.0) << profile;
  // The mass balance on the scene's uniform grid: Lx ∫∫ φ dy dz = the particles' volume.
  ASSERT_EQ(scene.continuum.stretching, 0.0);
  const double dy = r.height / double(scene.continuum.ny), dz = scene.channel.width / double(scene.continuum.nz);
  const double solids = scene.channel.length * r.field.map("phi").sum() * dy * dz;
  const double particles =
      total_particle_volume(scene.particles.count, scene.particles.diameter, scene.particles.polydispersity);
  EXPECT_NEAR(solids, particles, 1e-8 * particles) << profile;
}

TEST(SlowFixedPoints, TheHeightOfAnOrderedBedSettles) {
  expect_settled("profiles/later/paper_b28_n4500_l10_mupw0.15_sets21-25.h5",
                 fit_of({0.08321, 0.32565, 0.71482, 0.36764, 0.57696, 0.23452, 1.59196},
                        {0.96392, 0.11759, 0.44899, 0.11315, 0.62701, 0.42056, 3.3271}));
}

TEST(SlowFixedPoints, PhiOfIAndThePressureSettleWhereTheirPlainUpdateCrawls) {
  expect_settled("profiles/validation/paper_b28_n4500_l10_mupw0.01.h5",
                 fit_of({0.08321, 0.29954, 0.61631, 0.14832, 0.567, 0.24751, 1.87365},
                        {0.96392, 0.13085, 0.47394, 0.14832, 0.63034, 0.12531, 1.87365}));
}

}  // namespace
}  // namespace granflow::continuum
