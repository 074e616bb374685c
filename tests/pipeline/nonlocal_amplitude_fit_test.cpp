// The nonlocal amplitude fit (pipeline/nonlocal_amplitude_fit.hpp): which bins it fits, and that it
// finds the A that made a tail. The recovery's "DEM" is the nonlocal prediction of the shipped
// μpw = 0.15 scene at a known A, sampled at the profile's bins; the scene is solved on a coarser
// grid than the shipped one to keep the test fast (each evaluation is one nonlocal relaxation).
#include "granflow/pipeline/nonlocal_amplitude_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../cli/synthetic_profiles.hpp"
#include "granflow/continuum/bilinear_interpolation.hpp"
#include "granflow/continuum/prediction.hpp"
#include "granflow/continuum/validation.hpp"

namespace granflow::pipeline {
namespace {

io::Profiles shipped_bed() {
  io::Profiles p = io::read_profiles(GRANFLOW_SOURCE_DATA "/profiles/paper_b28_n4500_l10_mupw0.15.h5");
  p.scene.continuum.ny = 32;
  p.scene.continuum.nz = 16;
  return p;
}

const fitting::RheologyFile& shipped_fit() {
  static const fitting::RheologyFile f =
      fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/fitted_continuum.json");
  return f;
}

TEST(CreepingBins, AreTheResolvedSlowBinsWithinSixDiametersBelowTheBed) {
  const io::Profiles p = shipped_bed();
  const std::vector<CreepingBin> bins = creeping_bins(p);
  ASSERT_GE(bins.size(), kMinCreepingBins);
  const io::SectionMap &v = p.field("vx"), &phi = p.field("phi"), &s = p.std.at("vx");
  const double bed = continuum::dem_fixed_bed(p), v_max = v.maxCoeff(), sets = p.measurement.at("sets");
  for (const CreepingBin& b : bins) {
    EXPECT_GE(phi(b.i, b.k), continuum::kMaterialVolumeFraction);
    EXPECT_LT(v(b.i, b.k), continuum::kFlowingVelocityFraction * v_max) << "a flowing bin";
    EXPECT_GE(p.y[b.i], bed - kTailWindow) << "below the window";
    EXPECT_GE(v(b.i, b.k), 2.0 * s(b.i, b.k) / std::sqrt(sets)) << "below the DEM's noise";
  }
  // A Bagnold layer sheared down to the base has no bed and so no tail.
  EXPECT_TRUE(creeping_bins(testing::synthetic_profiles()).empty());
}

// Under the lateral stress wall law the sweep relaxes from the local state with its settled wall
// rows, as predict() does: the same flow rate and the same walls' force.
TEST(NonlocalAmplitudeFit, SweepKeepsTheLateralStressWallRows) {
  io::Profiles p = shipped_bed();
  p.scene.continuum.wall_law = io::WallLaw::lateral_stress;
  const continuum::Q6Source q6 = continuum::q6_from_profile_map(p);
  const io::Scene scene = fitting::continuum_scene(shipped_fit(), p.scene);
  const continuum::NonlocalPredictions sweep(scene, shipped_fit().rheology, q6);
  io::Scene nonlocal = scene;
  nonlocal.continuum.rheology = io::RheologyModel::nonlocal;
  nonlocal.continuum.nonlocal_amplitude = 0.5;
  const continuum::Prediction direct = continuum::predict(nonlocal, shipped_fit().rheology, q6);
  const continuum::Prediction swept = sweep.at(0.5);
  EXPECT_EQ(swept.flow_rate, direct.flow_rate);
  EXPECT_EQ(swept.wall_force, direct.wall_force);
  EXPECT_EQ(swept.field.notes.at("wall_law"), "lateral_stress");
}

TEST(NonlocalAmplitudeFit, RecoversTheAmplitudeThatMadeTheTail) {
  constexpr double kTrue = 0.8;
  io::Profiles p = shipped_bed();
  const continuum::Q6Source q6 = continuum::q6_from_profile_map(p);
  const continuum::NonlocalPredictions sweep(fitting::continuum_scene(shipped_fit(), p.scene),
                                             shipped_fit().rheology, q6);
  const io::Field made = sweep.at(kTrue).field;
  io::SectionMap& v = p.mean.at("vx");
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    for (Eigen::Index k = 0; k < v.cols(); ++k)
      v(i, k) = continuum::bilinear_interpolation(made.y, made.z, made.map("vx"), p.y[i], p.z[k]);
  p.std.at("vx") = 1e-3 * v;  // every slow bin resolved

  const std::optional<NonlocalAmplitudeFit> fit = fit_nonlocal_amplitude({&p}, {"made.h5"}, shipped_fit());
  ASSERT_TRUE(fit.has_value());
  // To the fit's tolerance (10⁻³ relative in A) and the fixed point's (10⁻⁶ in g).
  EXPECT_NEAR(fit->amplitude.value, kTrue, 5e-3 * kTrue);
  EXPECT_LT(fit->amplitude.rms_log_velocity, 1e-2);
  EXPECT_EQ(fit->amplitude.scenes, (std::vector<std::string>{"made"}));
  EXPECT_GE(fit->amplitude.n_points, long(kMinCreepingBins));
  EXPECT_LE(fit->amplitude.effective_points, double(fit->amplitude.n_points));
  EXPECT_LT(fit->amplitude.standard_error, 1e-2 * kTrue) << "an exact tail leaves no scatter";
  EXPECT_EQ(fit->amplitude.form, io::NonlocalForm::steady);

  // The same tail seen through the dynamic form: another equation, another A, and the file says which.
  const std::optional<NonlocalAmplitudeFit> dynamic = fit_nonlocal_amplitude(
      {&p}, {"made.h5"}, shipped_fit(), {io::NonlocalForm::dynamic, io::FluidityBase::zero_flux});
  ASSERT_TRUE(dynamic.has_value());
  EXPECT_EQ(dynamic->amplitude.form, io::NonlocalForm::dynamic);
  EXPECT_GT(std::abs(dynamic->amplitude.value - kTrue), 5e-3 * kTrue);
  EXPECT_GT(dynamic->amplitude.rms_log_velocity, fit->amplitude.rms_log_velocity);
}

// An A per state from a tail made with A_d = 0.8, A_o = 0.3 on the scene's own q6 map (its bed's
// columns run from q6 0.2 at the centre to 0.9 beside the walls): the fit recovers both, and the
// uniform fit of the same tail does not describe it.
TEST(NonlocalAmplitudeFit, RecoversTheAmplitudeOfEachState) {
  constexpr double kDisordered = 0.8, kOrdered = 0.3;
  io::Profiles p = shipped_bed();
  const continuum::Q6Source q6 = continuum::q6_from_profile_map(p);
  const continuum::NonlocalPredictions sweep(fitting::continuum_scene(shipped_fit(), p.scene),
                                             shipped_fit().rheology, q6);
  const io::Field made = sweep.at(kDisordered, kOrdered).field;
  io::SectionMap& v = p.mean.at("vx");
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    for (Eigen::Index k = 0; k < v.cols(); ++k)
      v(i, k) = continuum::bilinear_interpolation(made.y, made.z, made.map("vx"), p.y[i], p.z[k]);
  p.std.at("vx") = 1e-3 * v;

  NonlocalFitForm per_state;
  per_state.amplitude = fitting::AmplitudeOrderForm::linear_q6;
  const std::optional<NonlocalAmplitudeFit> fit = fit_nonlocal_amplitude({&p}, {"made.h5"}, shipped_fit(), per_state);
  ASSERT_TRUE(fit.has_value() && fit->amplitude.ordered.has_value());
  EXPECT_NEAR(fit->amplitude.value, kDisordered, 1e-2 * kDisordered);
  EXPECT_NEAR(*fit->amplitude.ordered, kOrdered, 1e-2 * kOrdered);
  EXPECT_LT(fit->amplitude.rms_log_velocity, 1e-2);
  EXPECT_TRUE(std::isfinite(fit->amplitude.ordered_standard_error));
  EXPECT_LE(std::abs(fit->amplitude.correlation), 1.0);
  const std::optional<NonlocalAmplitudeFit> uniform = fit_nonlocal_amplitude({&p}, {"made.h5"}, shipped_fit());
  ASSERT_TRUE(uniform.has_value());
  EXPECT_FALSE(uniform->amplitude.ordered.has_value());
  EXPECT_GT(uniform->amplitude.rms_log_velocity, 10.0 * fit->amplitude.rms_log_velocity);
}

TEST(NonlocalAmplitudeFit, NoProfileWithABedGivesNoAmplitude) {
  const io::Profiles sheared = testing::synthetic_profiles();
  EXPECT_FALSE(fit_nonlocal_amplitude({&sheared}, {"sheared.h5"}, shipped_fit()).has_value());
}

}  // namespace
}  // namespace granflow::pipeline
