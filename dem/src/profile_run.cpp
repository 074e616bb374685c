#include "granflow/dem/profile_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include "granflow/dem/checkpoint.hpp"
#include "granflow/dem/coarse_grain.hpp"
#include "granflow/dem/flow_history.hpp"
#include "granflow/dem/measurement_setup.hpp"
#include "granflow/dem/set_trend.hpp"
#include "granflow/dem/settling.hpp"
#include "granflow/dem/simulation_frame.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/interrupt.hpp"

namespace granflow::dem {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Where a run is; stored in the checkpoint's labels so a resumed run picks up the same stage.
struct RunState {
  std::string stage = "settling";   // settling → transient → measuring → done
  double tilt_time = 0.0;           // simulated time at the tilt
  double steady_time = NAN;         // when the steady-state test passed (NaN: not reached)
  std::size_t next_set = 0;         // sets finished
  double set_start = 0.0;           // simulated time the current set began
  double q6_cutoff = 0.0;
  std::string q6_cutoff_source;
  double bin_height = 0.0;
  double measure_wall_seconds = 0.0;   // wall time inside the averaging windows
  double measure_particle_steps = 0.0;
  double wall_seconds = 0.0;           // of all sessions before this one (NaN: not recorded)

  RunLabels labels() const {
    auto num = [](double v) {
      char b[40];
      std::snprintf(b, sizeof b, "%.17g", v);
      return std::string(b);
    };
    return {{"stage", stage},
            {"tilt_time", num(tilt_time)},
            {"steady_time", num(steady_time)},
            {"next_set", std::to_string(next_set)},
            {"set_start", num(set_start)},
            {"q6_cutoff", num(q6_cutoff)},
            {"q6_cutoff_source", q6_cutoff_source},
            {"bin_height", num(bin_height)},
            {"measure_wall_seconds", num(measure_wall_seconds)},
            {"measure_particle_steps", num(measure_particle_steps)},
            {"wall_seconds", num(wall_seconds)}};
  }
  static RunState from(const RunLabels& l, const std::string& path) {
    auto get = [&](const char* key) {
      auto it = l.find(key);
      if (it == l.end()) throw Error(path + ": checkpoint has no run label '" + key + "' (not a granflow dem run?)");
      return it->second;
    };
    RunState s;
    s.stage = get("stage");
    s.tilt_time = std::stod(get("tilt_time"));
    s.steady_time = std::stod(get("steady_time"));
    s.next_set = std::stoul(get("next_set"));
    s.set_start = std::stod(get("set_start"));
    s.q6_cutoff = std::stod(get("q6_cutoff"));
    s.q6_cutoff_source = get("q6_cutoff_source");
    s.bin_height = std::stod(get("bin_height"));
    s.measure_wall_seconds = std::stod(get("measure_wall_seconds"));
    s.measure_particle_steps = std::stod(get("measure_particle_steps"));
    // Checkpoints written before granflow kept the wall time do not know it.
    s.wall_seconds = l.count("wall_seconds") ? std::stod(l.at("wall_seconds")) : NAN;
    return s;
  }
};

// What a resumed run may change (profile_run.hpp): the wait for the steady state always, the
// averaging windows (run.sets, run.set_time, run.sample_interval) while no set has started, and
// once the sets have started their number, up from the sets done (more consecutive windows of the
// same set_time and sample_interval: the measurement a longer run would have made).
void require_resumable(const std::optional<io::Scene>& checkpointed, const RunState& state,
                       const io::Scene& scene, const std::string& path) {
  const bool measuring = state.stage == "measuring";
  std::optional<io::Scene> allowed = checkpointed;
  if (allowed) {
    allowed->run.max_steady_wait = scene.run.max_steady_wait;
    if (!measuring || scene.run.sets >= std::int64_t(state.next_set)) allowed->run.sets = scene.run.sets;
    if (!measuring) {
      allowed->run.set_time = scene.run.set_time;
      allowed->run.sample_interval = scene.run.sample_interval;
    }
  }
  if (!allowed || io::scene_to_toml(*allowed) != io::scene_to_toml(scene))
    throw Error(path + ": the checkpoint is of a different scene" +
                (measuring ? " (once the sets have started only run.max_steady_wait may change, and run.sets grow from the " +
                                 std::to_string(state.next_set) + " done)"
                           : " (only run.max_steady_wait, run.sets, run.set_time and run.sample_interval may change)"));
}

// Mass-averaged downslope velocity Σ m vx / Σ m and kinetic energy per particle.
FlowObservation observe(const Simulation& sim) {
  const ParticleState& s = sim.particles();
  double m = 0.0, p = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) m += s.mass[i], p += s.mass[i] * s.vx[i];
  return {sim.time(), sim.kinetic_energy() / double(s.size()), p / m};
}

}  // namespace

io::Profiles run_profiles(const io::Scene& scene, const ProfileRunOptions& options) {
  const auto wall_start = Clock::now();
  RunState state;
  std::optional<Simulation> sim;
  std::vector<SetFields> sets;
  std::optional<CrossSectionAccumulator> accumulator;
  std::optional<BinGrid> grid;
  FlowHistory history;
  auto make_measurement = [&] {
    grid = measurement_grid(scene, state.bin_height);
    accumulator.emplace(*grid, coarse_grain_options(scene, state.q6_cutoff));
  };

  if (options.resume) {
    if (options.checkpoint_path.empty()) throw Error("dem: --resume needs a checkpoint path");
    if (!std::filesystem::exists(options.checkpoint_path))
      throw Error(options.checkpoint_path + ": no checkpoint to resume from");
    LoadedCheckpoint loaded = read_checkpoint(options.checkpoint_path, options.threads);
    state = RunState::from(loaded.labels, options.checkpoint_path);
    // A run whose wait ran out before the steady state, resumed with a scene that waits longer
    // (the wait counts from tilt_time + settle_time), goes back to the transient: sets of a flow
    // that had not settled are dropped, the flow history is kept. The resume rule then applies
    // to a run that has no sets.
    const bool wait_left =
        loaded.simulation.time() < state.tilt_time + scene.run.settle_time + scene.run.max_steady_wait;
    if (state.stage == "measuring" && !std::isfinite(state.steady_time) && wait_left) {
      state.stage = "transient";
      state.next_set = 0;
      state.measure_wall_seconds = state.measure_particle_steps = 0.0;
    }
    require_resumable(loaded.scene, state, scene, options.checkpoint_path);
    sim.emplace(std::move(loaded.simulation));
    io::Hdf5Reader in(options.checkpoint_path, kCheckpointFormat, kCheckpointVersion);
    history.load(in);
    if (state.stage == "measuring") {
      make_measurement();
      accumulator->load(in, "/measurement/current");
      // Fewer sets than the checkpoint's set in progress would drop its samples but keep them in
      // the history: the sets may end only where one ended.
      if (state.next_set >= std::size_t(scene.run.sets) && accumulator->samples() > 0)
        throw Error(options.checkpoint_path + ": the checkpoint is inside set " + std::to_string(state.next_set + 1) +
                    "; resume with run.sets of at least " + std::to_string(state.next_set + 1));
      for (std::size_t k = 0; k < state.next_set; ++k) sets.push_back(load_set(in, "/measurement/set" + std::to_string(k)));
    }
  } else if (options.settled) {
    if (options.settled->particles().size() != std::size_t(scene.particles.count))
      throw Error("dem: the settled state has " + std::to_string(options.settled->particles().size()) +
                  " particles, the scene " + std::to_string(scene.particles.count));
    sim.emplace(*options.settled);
    sim->set_threads(options.threads);
    sim->set_model(model_from_scene(scene));  // the scene's law (untilted) on the given particles
  } else {
    sim.emplace(Simulation::channel(scene, options.threads));
  }

  double last_checkpoint = sim->time();
  auto checkpoint = [&](bool now) {
    if (options.checkpoint_path.empty()) return;
    if (!now && sim->time() - last_checkpoint < options.checkpoint_every - 0.5 * sim->model().dt) return;
    CheckpointExtras extras;
    extras.scene = &scene;
    extras.provenance = &options.provenance;
    RunState now_state = state;
    now_state.wall_seconds = state.wall_seconds + seconds_since(wall_start);
    extras.labels = now_state.labels();
    extras.write_more = [&](io::Hdf5Writer& out) {
      history.save(out);
      if (state.stage != "measuring") return;
      accumulator->save(out, "/measurement/current");
      for (std::size_t k = 0; k < sets.size(); ++k) save_set(out, "/measurement/set" + std::to_string(k), sets[k]);
    };
    write_checkpoint(options.checkpoint_path, *sim, extras);
    last_checkpoint = sim->time();
  };
  // Advances by duration in chunks that end at checkpoint and snapshot times. Sampling is tied to
  // the global step count, so how a stretch is cut into chunks does not change the samples.
  auto next_multiple = [&](double every) {
    return every > 0.0 ? state.tilt_time + every * (std::floor((sim->time() - state.tilt_time) / every + 1e-9) + 1.0)
                       : INFINITY;
  };
  auto advance = [&](double duration, const std::string& stage, double sample_interval,
                     const std::function<void(const Simulation&)>& sample) {
    const double half_step = 0.5 * sim->model().dt;
    const double end = sim->time() + duration;
    while (sim->time() < end - half_step) {
      const double snapshot_time = options.snapshot ? next_multiple(options.snapshot_every) : INFINITY;
      const double stop = std::min({end, last_checkpoint + options.checkpoint_every, snapshot_time});
      try {  // a progress callback that throws io::Interrupted stops the run between batches
        sim->advance(std::max(stop - sim->time(), sim->model().dt), stage, options.progress, options.progress_interval,
                     sample_interval, sample);
      } catch (const io::Interrupted&) {
        checkpoint(true);
        throw;
      }
      if (std::abs(sim->time() - snapshot_time) < half_step) options.snapshot(*sim);
      checkpoint(false);
    }
  };

  if (state.stage == "settling") {
    if (!options.settled) settle_untilted(*sim, SettleOptions{}, options.progress);
    sim->set_gravity(gravity_at_inclination(io::inclination_rad(scene.channel)));
    state.stage = "transient";
    state.tilt_time = sim->time();
    checkpoint(true);
  }

  if (state.stage == "transient") {
    // The steady-state test watches the last window; a resumed run re-fills it first.
    SteadyStateCriterion criterion = options.steady;
    criterion.window = scene.run.steady_window;
    SteadyStateDetector detector(criterion);
    bool steady = false;
    auto watch = [&](const Simulation& s) {
      const FlowObservation o = observe(s);
      detector.add(o);
      history.add(o);
      steady = detector.steady();
    };
    const double earliest = state.tilt_time + scene.run.settle_time;
    const double latest = earliest + scene.run.max_steady_wait;
    const double half_step = 0.5 * sim->model().dt;
    if (sim->time() < earliest - half_step) advance(earliest - sim->time(), "transient", options.observation_interval, watch);
    while (!steady && sim->time() < latest - half_step)
      advance(std::min(criterion.window, latest - sim->time()), "transient", options.observation_interval, watch);
    state.steady_time = steady ? sim->time() : NAN;
    // Bins and the q6 cut-off are fixed on the state that starts the measurement.
    MeasurementFrame start;
    fill_frame(*sim, false, start);
    const MeasurementSetup setup = measurement_setup(scene, start);
    state.bin_height = setup.bin_height;
    state.q6_cutoff = setup.q6_cutoff;
    state.q6_cutoff_source = setup.q6_cutoff_source;
    state.stage = "measuring";
    state.set_start = sim->time();
    make_measurement();
    checkpoint(true);
  }

  if (state.stage == "measuring") {
    MeasurementFrame frame;
    // Contacts are listed only when a stress field is asked for.
    const bool contacts = measurement_needs_contacts(scene);
    auto sample = [&](const Simulation& s) {
      history.add(observe(s));
      fill_frame(s, contacts, frame);
      accumulator->add_sample(frame);
    };
    while (state.next_set < std::size_t(scene.run.sets)) {
      const double remaining = state.set_start + scene.run.set_time - sim->time();
      const auto t0 = Clock::now();
      const std::int64_t steps0 = sim->step_count();
      if (remaining > 0.5 * sim->model().dt) advance(remaining, "measuring set " + std::to_string(state.next_set + 1), scene.run.sample_interval, sample);
      state.measure_wall_seconds += seconds_since(t0);
      state.measure_particle_steps += double(sim->step_count() - steps0) * double(sim->particles().size());
      sets.push_back(accumulator->finish());
      accumulator->reset();
      ++state.next_set;
      state.set_start = sim->time();
      checkpoint(true);
    }
    state.stage = "done";
  }

  io::Profiles p = combine_sets(*grid, sets);
  p.scene = scene;
  p.provenance = options.provenance;
  p.provenance.threads = sim->threads();
  p.provenance.wall_time_seconds = state.wall_seconds + seconds_since(wall_start);  // NaN: earlier sessions unknown
  p.provenance.particle_steps_per_second =
      state.measure_wall_seconds > 0 ? state.measure_particle_steps / state.measure_wall_seconds : 0.0;
  const bool reached = std::isfinite(state.steady_time);
  p.measurement_notes["steady_state"] = reached ? "reached" : "not reached";
  p.measurement["steady_state_time"] = reached ? state.steady_time - state.tilt_time : -1.0;
  p.measurement["tilt_time"] = state.tilt_time;
  p.measurement["measurement_start"] = state.set_start - double(scene.run.sets) * scene.run.set_time;
  p.measurement["set_time"] = scene.run.set_time;
  p.measurement["sample_interval"] = scene.run.sample_interval;
  p.measurement["q6_cutoff"] = state.q6_cutoff;
  p.measurement_notes["q6_cutoff_source"] = state.q6_cutoff_source;
  p.measurement["base_bed_packing_fraction"] = sim->base().bed_packing_fraction;
  p.measurement["base_slice_packing_fraction"] = sim->base().slice_packing_fraction;
  p.history = history.series();
  record_set_trend(p);  // a transient that passed the steady-state test shows here
  return p;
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
  if (state.stage != "settling") status.tilt_time = state.tilt_time;
  if (state.stage == "measuring")  // the sets follow one another: set k began at start + k set_time
    status.measurement_start = state.set_start - double(state.next_set) * status.scene.run.set_time;
  if (state.stage == "transient")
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
