#include "granflow/dem/profile_run.hpp"

#include <algorithm>
#include <string_view>

#include "granflow/dem/checkpoint.hpp"
#include "granflow/dem/native_engine.hpp"
#include "granflow/dem/run_schedule.hpp"
#include "granflow/dem/run_state.hpp"
#include "granflow/io/error.hpp"

namespace granflow::dem {

io::Profiles run_profiles(const io::Scene& scene, const ProfileRunOptions& options) {
  ScheduleOptions schedule;
  schedule.steady = options.steady;
  schedule.provenance = options.provenance;
  RunRecord run;
  NativeEngine engine(scene, options, run, schedule.started);
  return run_schedule(scene, engine, run, schedule);
}

namespace {
constexpr std::string_view kCheckpointSuffix = ".checkpoint.h5";
}

std::string checkpoint_path_for(const std::string& profiles_path) {
  std::string path = profiles_path;
  path.append(kCheckpointSuffix);
  return path;
}

std::string profiles_path_of_checkpoint(const std::string& checkpoint_path) {
  const std::string_view path = checkpoint_path;
  if (path.size() <= kCheckpointSuffix.size() || !path.ends_with(kCheckpointSuffix)) return "";
  return std::string(path.substr(0, path.size() - kCheckpointSuffix.size()));
}

RunStatus read_run_status(const std::string& checkpoint_path, const SteadyStateCriterion& criterion) {
  LoadedCheckpoint loaded = read_checkpoint(checkpoint_path, 1);
  if (!loaded.scene) throw Error(checkpoint_path + ": checkpoint has no scene (not a granflow dem run?)");
  const RunState state = RunState::from(loaded.labels, checkpoint_path);
  io::Hdf5Reader in(checkpoint_path, kCheckpointFormat, kCheckpointVersion);
  RunStatus status;
  FlowHistory& history = status.history;
  history.load(in);

  status.scene = *loaded.scene;
  status.stage = state.stage;
  status.time = loaded.simulation.time();
  status.steady_time = state.steady_time;
  status.sets_done = state.next_set;
  status.wall_seconds = state.wall_seconds;
  if (state.stage != RunStage::settling) status.tilt_time = state.tilt_time;
  if (state.stage == RunStage::measuring)  // the sets follow one another: set k began at start + k set_time
    status.measurement_start = state.set_start - double(state.next_set) * status.scene.run.set_time;
  if (state.stage == RunStage::transient)
    status.wait_left = std::max(0.0, state.tilt_time + status.scene.run.settle_time + status.scene.run.max_steady_wait - status.time);
  SteadyStateCriterion test = criterion;
  test.window = status.scene.run.steady_window;
  SteadyStateDetector detector(test);
  status.max_relative_drift = test.max_relative_drift;
  const std::size_t n = history.time.size();
  for (std::size_t k = 0; k < n; ++k) {
    detector.add({history.time[k], history.kinetic_energy[k], history.flow_velocity[k]});
    if (history.time[k] <= history.time[n - 1] - test.window) status.flow_velocity_window_ago = history.flow_velocity[k];
  }
  if (n > 0) status.flow_velocity = history.flow_velocity[n - 1];
  status.flow_velocity_drift = detector.flow_velocity_drift();
  status.kinetic_energy_drift = detector.kinetic_energy_drift();
  return status;
}

}  // namespace granflow::dem
