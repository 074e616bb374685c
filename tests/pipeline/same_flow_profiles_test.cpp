// Several profiles of one flow (io::same_flow: measurements of one run at different times): the
// order closure and the nonlocal amplitude see only the latest of them (rheology_from_data.hpp),
// and leave-one-scene-out holds them out together (leave_one_out.hpp), so that no state of a
// left-out scene is in its fit.
#include <gtest/gtest.h>

#include "../cli/synthetic_profiles.hpp"
#include "granflow/pipeline/leave_one_out.hpp"
#include "granflow/pipeline/rheology_from_data.hpp"

namespace granflow::pipeline {
namespace {

// A steady profile of the μpw scene whose measurement started at `start` (NaN: not recorded).
io::Profiles measured_at(double wall_friction, double start, std::int64_t sets = 4) {
  io::Profiles p = testing::synthetic_profiles(20.0, 10.0, wall_friction);
  p.scene.run.sets = sets;
  p.steady_state = io::SteadyState::reached;
  if (std::isfinite(start)) p.measurement["measurement_start"] = start;
  return p;
}

std::vector<double> starts_of(const TrainingData& data) {
  std::vector<double> starts;
  for (const io::Profiles& p : data.steady_profiles) starts.push_back(p.measurement.at("measurement_start"));
  return starts;
}

TEST(SameFlowProfiles, TheOrderFieldIsTheLatestMeasurementsInEitherOrder) {
  const io::Profiles early = measured_at(0.15, 576.0), late = measured_at(0.15, 2576.0, 25), other = measured_at(0.1, 900.0);
  for (const bool late_first : {false, true}) {
    TrainingData data;
    data.measure = fitting::FrictionMeasure::invariant;
    add_profiles(data, late_first ? late : early, late_first ? "late" : "early");
    add_profiles(data, other, "other");
    add_profiles(data, late_first ? early : late, late_first ? "early" : "late");
    EXPECT_EQ(starts_of(data), (std::vector<double>{2576.0, 900.0})) << "late first: " << late_first;
    EXPECT_EQ(data.steady_sources, (std::vector<std::string>{"late", "other"}));
    // every state's bins are fitted
    TrainingData one;
    one.measure = fitting::FrictionMeasure::invariant;
    add_profiles(one, early, "early");
    EXPECT_EQ(data.bins.size(), 3 * one.bins.size());
  }
}

TEST(SameFlowProfiles, WithoutTimesBothAreKept) {
  TrainingData data;
  add_profiles(data, measured_at(0.15, NAN), "a");
  add_profiles(data, measured_at(0.15, 2576.0, 25), "b");
  EXPECT_EQ(data.steady_sources, (std::vector<std::string>{"a", "b"}));
}

// The nonlocal amplitude's beds with more creep profiles: a later state replaces its flow's earlier
// input, another flow's joins, a transient and an input passed again add nothing.
TEST(SameFlowProfiles, CreepProfilesGiveEachFlowItsLatestBed) {
  const io::Profiles early = measured_at(0.15, 576.0), other = measured_at(0.1, 900.0);
  const io::Profiles late = measured_at(0.15, 2576.0, 25), third = measured_at(0.05, 1200.0);
  io::Profiles transient = measured_at(0.3, 800.0);
  transient.steady_state = io::SteadyState::not_reached;
  TrainingData data;
  data.measure = fitting::FrictionMeasure::invariant;
  add_profiles(data, early, "early");
  add_profiles(data, other, "other");
  RheologyFitSettings settings;
  settings.creep_profiles = {&late, &third, &transient, &other};
  settings.creep_sources = {"late", "third", "transient", "other"};
  const TrainingData beds = creeping_bed_profiles(data, settings);
  EXPECT_EQ(beds.steady_sources, (std::vector<std::string>{"late", "other", "third"}));
  EXPECT_EQ(starts_of(beds), (std::vector<double>{2576.0, 900.0, 1200.0}));
  EXPECT_EQ(data.steady_sources, (std::vector<std::string>{"early", "other"})) << "the inputs' own list is unchanged";
}

TEST(SameFlowProfiles, LeaveOneOutHoldsOutTheWholeFlow) {
  const io::Profiles early = measured_at(0.15, 576.0), late = measured_at(0.15, 2576.0, 25), other = measured_at(0.1, 900.0);
  const std::vector<const io::Profiles*> profiles = {&early, &other, &late};
  EXPECT_EQ(fit_without(profiles, 0), (std::vector<std::size_t>{1}));
  EXPECT_EQ(fit_without(profiles, 2), (std::vector<std::size_t>{1}));
  EXPECT_EQ(fit_without(profiles, 1), (std::vector<std::size_t>{0, 2}));
  // and the fold's creep profiles are the other flows' only
  RheologyFitSettings settings;
  settings.creep_profiles = {&late, &other};
  settings.creep_sources = {"late", "other"};
  const RheologyFitSettings fold = fold_settings(settings, early.scene);
  EXPECT_EQ(fold.creep_sources, (std::vector<std::string>{"other"}));
  ASSERT_EQ(fold.creep_profiles.size(), 1u);
  EXPECT_EQ(fold.creep_profiles[0], &other);
}

}  // namespace
}  // namespace granflow::pipeline
