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

TEST(SameFlowProfiles, LeaveOneOutHoldsOutTheWholeFlow) {
  const io::Profiles early = measured_at(0.15, 576.0), late = measured_at(0.15, 2576.0, 25), other = measured_at(0.1, 900.0);
  const std::vector<const io::Profiles*> profiles = {&early, &other, &late};
  EXPECT_EQ(fit_without(profiles, 0), (std::vector<std::size_t>{1}));
  EXPECT_EQ(fit_without(profiles, 2), (std::vector<std::size_t>{1}));
  EXPECT_EQ(fit_without(profiles, 1), (std::vector<std::size_t>{0, 2}));
}

}  // namespace
}  // namespace granflow::pipeline
