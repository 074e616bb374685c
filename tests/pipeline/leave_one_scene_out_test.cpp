// Leave-one-scene-out on the shipped data (pipeline/leave_one_out.hpp) with the demo's fit rules:
// each steady scene predicted with the rheology, wall ratio and order closure fitted to the
// others, its q6 map from the closure — the scene file alone. Every threshold here is on scenes
// the fit did not see. They are set from the measured held-out numbers (`make demo`,
// docs/validation.md "leave-one-scene-out from the scene alone") with a margin for the solver's
// and the fit's platform rounding, so that a change that makes the prediction worse fails; they
// are not the targets of docs/findings.md, which the closure does not yet meet.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "granflow/fitting/rheology_file.hpp"
#include "granflow/pipeline/leave_one_out.hpp"
#include "granflow/pipeline/nonlocal_amplitude_fit.hpp"
#include "granflow/pipeline/shipped_data.hpp"

namespace granflow::pipeline {
namespace {

// Held-out thresholds (measured worst in the comment beside each).
constexpr double kFlowRate = 0.50;  // |Q_c − Q_d| / Q_d: worst 0.464 (μpw = 0.15), target 0.15
constexpr double kQ6Rms = 0.30;     // RMS over the flowing bins: worst 0.270 (μpw = 0.15), target 0.15
constexpr double kFixedBed = 4.75;  // |bed_c − bed_d| in d: worst 4.31 (μpw = 0.15), target 2

// One test: ctest runs each test in its own process, and the leave-one-out is the whole cost.
TEST(LeaveOneSceneOut, HeldOutScenesFromTheSceneAlone) {
  const ShippedData data = read_shipped_data(GRANFLOW_SOURCE_DATA);
  const auto paper = fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json");
  const RheologyFitSettings settings = shipped_fit_settings(paper);
  const std::vector<NamedValidation> dem =
      leave_one_out(data.steady, data.steady_paths, fitting::FrictionMeasure::continuum, settings);
  const std::vector<NamedValidation> closure = leave_one_out(
      data.steady, data.steady_paths, fitting::FrictionMeasure::continuum, settings, {OrderSource::closure, true});
  ASSERT_GE(closure.size(), 8u) << "the shipped steady scenes";
  for (std::size_t r = 0; r < closure.size(); ++r) {
    const std::string& name = closure[r].name;
    const ValidationRun& run = closure[r].run;
    const continuum::ValidationReport& c = run.report;
    std::printf("%-40s Q error dem map %+6.1f %%, closure %+6.1f %% ± %.1f %% (%s 2σ); vx L2 %5.1f %%; q6 RMS %.3f; "
                "bed %.2f / %.2f\n",
                name.c_str(), 100 * dem[r].run.report.flow_rate_rel_error, 100 * c.flow_rate_rel_error,
                100 * run.flow_rate_continuum_std / c.flow_rate_dem,
                run.flow_rate_within_2sigma.value_or(false) ? "within" : "outside", 100 * c.vx_rel_l2, c.q6_rms,
                c.fixed_bed_dem, c.fixed_bed_continuum);
    // predicted from the scene alone
    ASSERT_TRUE(run.failure.empty()) << name << ": " << run.failure;
    EXPECT_EQ(run.prediction.field.notes.at("q6_source"), "closure") << name;
    // the held-out thresholds
    EXPECT_LT(std::abs(c.flow_rate_rel_error), kFlowRate) << name;
    EXPECT_LT(c.q6_rms, kQ6Rms) << name;
    EXPECT_GT(c.q6_rms, 0.0) << name << ": a closure map cannot equal the DEM's";
    EXPECT_LT(std::abs(c.fixed_bed_continuum - c.fixed_bed_dem), kFixedBed) << name;
    // with the DEM's own map the order error is only its interpolation to the bins
    EXPECT_LT(dem[r].run.report.q6_rms, 0.03) << name;
    // a finite, non-zero band from the fits' covariance (its calibration is the demo's table)
    ASSERT_TRUE(run.band.has_value()) << name;
    EXPECT_GT(run.band->parameters, 6) << name << ": rheology, wall ratio and closure";
    EXPECT_TRUE(std::isfinite(run.flow_rate_continuum_std)) << name << ": " << run.band->note;
    EXPECT_GT(run.flow_rate_continuum_std, 0.0) << name;
  }
}

// The nonlocal rheology out of sample: each steady scene with a creeping bed predicted with its own
// q6 map, the rheology and wall ratio fitted to the other steady scenes, and A to the other flows'
// latest steady beds (a later state of the held-out flow left out with it). Held-out thresholds,
// the measured worst beside each (`make demo`, README "The creeping bed"); the targets (bed within
// 1 d, tail within a factor of 2 over 6 d, Q no worse than local) hold on β = 22°, μpw = 0.05 and
// μpw = 0.1 with N = 3000; on the ordered μpw = 0.1, N = 4500 scene the tail holds and the bed is
// 1.2 d low, Q one point further off than the local model's; the μpw = 0.15 flow's steady state
// (its later sets 21–25, held out with its flow's fold) misses by as little: bed 1.1 d, tail 2.0
// times at 2 d, Q 1.9 points; its passing state (sets 1–4, the bed still compacting) creeps 3–40
// times slower than the DEM at the steady beds' A.
constexpr double kNonlocalFixedBed = 1.35;   // |bed_c − bed_d| in d: worst 1.21 (μpw = 0.1, N = 4500), target 1
constexpr double kNonlocalTail = 4.0;        // |ln(v_c/v_d)| 2–6 d below the bed: worst 3.73 (μpw = 0.15 sets 1–4), target ln 2
constexpr double kNonlocalFlowRate = 0.42;   // |Q_c − Q_d| / Q_d: worst 0.392 (μpw = 0.05)
constexpr double kNonlocalOverLocal = 0.025;  // |Q error| nonlocal − local: worst +0.019 (μpw = 0.15 sets 21–25), target ≤ 0

TEST(LeaveOneSceneOut, HeldOutCreepingBedsWithTheNonlocalRheology) {
  const ShippedData data = read_shipped_data(GRANFLOW_SOURCE_DATA);
  const auto paper = fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json");
  RheologyFitSettings settings = shipped_fit_settings(paper, data);
  const ProfilesSet nonlocal = with_scene_change(data.steady, data.steady_paths,
                                                 [](io::Scene& s) { s.continuum.rheology = io::RheologyModel::nonlocal; });
  const std::vector<const io::Profiles*> pointers = nonlocal.pointers();
  std::vector<std::size_t> creeping;
  for (std::size_t r = 0; r < pointers.size(); ++r)
    if (creeping_bins(*pointers[r]).size() >= kMinCreepingBins) creeping.push_back(r);
  ASSERT_GE(creeping.size(), 4u) << "μpw = 0.15, 0.1 (N = 3000 and 4500) and 0.05 have creeping beds";
  std::vector<NamedValidation> local =
      leave_one_out(data.steady, data.steady_paths, fitting::FrictionMeasure::continuum, settings, {}, creeping);
  settings.fit_nonlocal_amplitude = true;
  std::vector<NamedValidation> rows =
      leave_one_out(pointers, data.steady_paths, fitting::FrictionMeasure::continuum, settings, {}, creeping);
  // and the later steady states with a creeping bed, each with its flow's fold
  const std::vector<HeldOutBed> later =
      held_out_beds(data.steady, data.steady_paths, data.later.pointers(), data.later.paths, shipped_fit_settings(paper, data));
  EXPECT_FALSE(later.empty()) << "the μpw = 0.15 flow's sets 21–25 have a creeping bed";
  for (const HeldOutBed& bed : later) local.push_back(bed.local), rows.push_back(bed.nonlocal);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string& name = rows[r].name;
    ASSERT_TRUE(rows[r].run.failure.empty()) << name << ": " << rows[r].run.failure;
    const continuum::ValidationReport& n = rows[r].run.report;
    const continuum::ValidationReport& l = local[r].run.report;
    std::printf("%-40s A %.2f; bed %.2f / %.2f (local %.2f); Q error %+.1f %% (local %+.1f %%)\n", name.c_str(),
                rows[r].run.prediction.nonlocal_amplitude, n.fixed_bed_dem, n.fixed_bed_continuum,
                l.fixed_bed_continuum, 100 * n.flow_rate_rel_error, 100 * l.flow_rate_rel_error);
    EXPECT_EQ(rows[r].run.prediction.field.notes.at("rheology"), "nonlocal") << name;
    EXPECT_GT(rows[r].run.prediction.nonlocal_amplitude, 0.0) << name;
    EXPECT_LT(std::abs(n.fixed_bed_continuum - n.fixed_bed_dem), kNonlocalFixedBed) << name;
    EXPECT_LT(std::abs(n.flow_rate_rel_error), kNonlocalFlowRate) << name;
    EXPECT_LT(std::abs(n.flow_rate_rel_error) - std::abs(l.flow_rate_rel_error), kNonlocalOverLocal) << name;
    for (std::size_t t = 0; t < continuum::kTailDepths.size(); ++t) {
      if (!std::isfinite(n.tail_dem[t])) continue;  // a bed thinner than this depth
      EXPECT_LT(std::abs(std::log(n.tail_continuum[t] / n.tail_dem[t])), kNonlocalTail)
          << name << " at " << continuum::kTailDepths[t] << " d";
    }
  }
}

// The lateral stress wall law, held out with each scene's own DEM q6 map (README "wall laws",
// `make demo`): K*(I) and the sliding fraction fitted to the others with the rheology. It carries
// the walls' normal stress from one flow to another better than the constant ratio: mean |error|
// 10.8 % against 14.9 %, the largest 23.7 % (μpw = 0.01) against 40.3 % (μpw = 0.05).
constexpr double kLateralMeanError = 0.125;  // mean |Q_c − Q_d| / Q_d over the held-out scenes: 0.108
constexpr double kLateralFlowRate = 0.27;    // each scene: worst 0.237 (μpw = 0.01)

TEST(LeaveOneSceneOut, HeldOutScenesWithTheLateralStressWallLaw) {
  const ShippedData data = read_shipped_data(GRANFLOW_SOURCE_DATA);
  const auto paper = fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json");
  const RheologyFitSettings settings = shipped_fit_settings(paper);
  const ProfilesSet lateral = with_scene_change(data.steady, data.steady_paths,
                                                [](io::Scene& s) { s.continuum.wall_law = io::WallLaw::lateral_stress; });
  const std::vector<const io::Profiles*> pointers = lateral.pointers();
  const std::vector<NamedValidation> constant =
      leave_one_out(data.steady, data.steady_paths, fitting::FrictionMeasure::continuum, settings);
  const std::vector<NamedValidation> rows =
      leave_one_out(pointers, data.steady_paths, fitting::FrictionMeasure::continuum, settings);
  double lateral_sum = 0.0, constant_sum = 0.0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string& name = rows[r].name;
    ASSERT_TRUE(rows[r].run.failure.empty()) << name << ": " << rows[r].run.failure;
    EXPECT_EQ(rows[r].run.prediction.field.notes.at("wall_law"), "lateral_stress") << name;
    const double error = std::abs(rows[r].run.report.flow_rate_rel_error);
    EXPECT_LT(error, kLateralFlowRate) << name;
    lateral_sum += error, constant_sum += std::abs(constant[r].run.report.flow_rate_rel_error);
    std::printf("%-45s flow-rate error: lateral stress %+.1f %%, constant ratio %+.1f %%\n", name.c_str(),
                100 * rows[r].run.report.flow_rate_rel_error, 100 * constant[r].run.report.flow_rate_rel_error);
  }
  EXPECT_LT(lateral_sum / double(rows.size()), kLateralMeanError);
  EXPECT_LT(lateral_sum, constant_sum) << "the wall law that follows the flow no longer beats the constant ratio";
}

}  // namespace
}  // namespace granflow::pipeline
