#include "granflow/dem/lammps_engine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>

#include "granflow/dem/lammps_deck.hpp"
#include "granflow/dem/measurement_setup.hpp"
#include "granflow/dem/settling.hpp"
#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The observations a flow stage printed: "step KE/N vx" (the tilt is step 0).
std::vector<FlowObservation> read_observations(const std::string& path, double dt) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": LAMMPS wrote no observations", ErrorKind::internal);
  std::vector<FlowObservation> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    long long step = 0;
    double ke = 0.0, vx = 0.0;
    if (std::sscanf(line.c_str(), "%lld %lf %lf", &step, &ke, &vx) != 3)
      throw Error(path + ": unreadable observation \"" + line + "\"", ErrorKind::internal);
    out.push_back({double(step) * dt, ke, vx});
  }
  return out;
}

// The scene's own channel, or a check that the given settled state is of the scene.
const Simulation& initial_state(const io::Scene& scene, const Simulation* settled, std::optional<Simulation>& channel) {
  if (!settled) return channel.emplace(Simulation::channel(scene, 1));
  require_settled_state_of(scene, *settled, "dem --engine lammps");
  return *settled;
}

}  // namespace

LammpsEngine::LammpsEngine(const io::Scene& scene, const LammpsRunOptions& options)
    : scene_(scene),
      options_(options),
      stages_(find_lammps(options.ranks), options.ranks, options.work_folder),
      initial_(&initial_state(scene, options.settled, channel_)),
      folder_(options.work_folder),
      // The state the next stage starts from: a restart the last stage wrote, or the settled
      // state's data file (read_data 1; its contact histories are zero, the native engine's are not).
      state_(options.settled ? kLammpsDataFile : "flow0.restart") {
  write_lammps_work_folder(scene, *initial_, folder_, options.ranks);
  for (const auto& entry : fs::directory_iterator(fs::path(folder_) / kLammpsDumpFolder)) fs::remove(entry.path());
  for (std::size_t i = 0; i < initial_->particles().size(); ++i) total_mass_ += initial_->particles().mass[i];
}

// Progress, stage by stage (LAMMPS runs whole stages): simulated particle-steps per wall second
// over the stages so far, the ETA of the current stage's end, and the last observed KE and flow
// rate (Σ ½ m v² = N · KE per particle, Q = Σ m vx / Lx = M v̄x / Lx).
void LammpsEngine::report(const std::string& stage, double time, double end_time) const {
  if (!options_.progress) return;
  const double particles = double(scene_.particles.count);
  Progress p;
  p.stage = stage;
  p.time = time;
  p.end_time = end_time;
  p.particle_steps_per_second = stage_seconds_ > 0.0 ? stage_particle_steps_ / stage_seconds_ : 0.0;
  p.eta_seconds =
      p.particle_steps_per_second > 0.0 ? (end_time - time) / dt() * particles / p.particle_steps_per_second : NAN;
  p.kinetic_energy = particles * last_.kinetic_energy;
  p.flow_rate = total_mass_ * last_.flow_velocity / scene_.channel.length;
  options_.progress(p);
}

std::string LammpsEngine::run_stage(const std::string& name, const LammpsVariables& vars, std::int64_t steps) {
  const auto t0 = Clock::now();
  std::string log = stages_.run(name, vars);
  stage_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
  stage_particle_steps_ += double(steps) * double(scene_.particles.count);
  return log;
}

LammpsVariables LammpsEngine::state_variables() const {
  return {{"state", state_}, {"read_data", state_ == kLammpsDataFile ? "1" : "0"}};
}

void LammpsEngine::next_state(const std::string& restart) {
  if (state_ != kLammpsDataFile) fs::remove(fs::path(folder_) / state_);
  state_ = restart;
}

// Settle untilted, tilt (LAMMPS's time 0 is the tilt from here on) — unless the state is settled.
void LammpsEngine::settle_and_tilt() {
  if (options_.settled) {
    tilt_time_ = options_.settled->time();
    return;
  }
  report("lammps settling", 0.0, 0.0);
  const std::string log = stages_.run("settle", {{"stage", "settle"}, {"state", kLammpsDataFile}, {"out", state_}});
  const LoopTimes loops = read_loop_times(log);
  // soft runs at dt·dt_factor, the last (relaxation) at dt
  for (std::size_t k = 0; k < loops.steps.size(); ++k)
    tilt_time_ += double(loops.steps[k]) * dt() * (k + 1 < loops.steps.size() ? SettleOptions{}.dt_factor : 1.0);
}

void LammpsEngine::flow(double duration, const ObservationSink& observe) {
  const std::string out = "flow" + std::to_string(flow_stages_ + 1) + ".restart";
  const std::string observations = "observations" + std::to_string(flow_stages_) + ".txt";
  const std::int64_t steps = lammps_steps(duration, dt());
  report("lammps transient", since_tilt_, since_tilt_ + double(steps) * dt());
  LammpsVariables vars = state_variables();
  vars.insert(vars.end(), {{"stage", "flow"}, {"out", out}, {"steps", std::to_string(steps)}, {"observations", observations}});
  run_stage("flow" + std::to_string(flow_stages_), vars, steps);
  for (const FlowObservation& o : read_observations((fs::path(folder_) / observations).string(), dt())) {
    const std::int64_t step = std::llround(o.time / dt());
    if (step <= observed_step_) continue;
    observed_step_ = step;
    last_ = o;
    observe(o);
  }
  next_state(out);
  since_tilt_ += double(steps) * dt();
  ++flow_stages_;
}

MeasuredWork LammpsEngine::run_measure_stage() {
  const std::int64_t steps = std::min(chunk_steps_, total_steps_ - run_steps_);
  const std::string out = "measure" + std::to_string(measure_stages_ + 1) + ".restart";
  report("lammps measuring", measure_start_ + double(run_steps_) * dt(), measure_start_ + double(total_steps_) * dt());
  LammpsVariables vars = state_variables();
  vars.insert(vars.end(), {{"stage", "measure"}, {"out", out}, {"steps", std::to_string(steps)},
                           {"reset_clock", measure_stages_ == 0 ? "1" : "0"}});
  const std::string log = run_stage("measure" + std::to_string(measure_stages_), vars, steps);
  if (version_.empty()) version_ = lammps_version(log);
  MeasuredWork work;
  const LoopTimes loops = read_loop_times(log);
  for (std::size_t k = 0; k < loops.steps.size(); ++k)
    work.seconds += loops.seconds[k], work.particle_steps += double(loops.steps[k]) * double(scene_.particles.count);
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(fs::path(folder_) / kLammpsDumpFolder)) files.push_back(entry.path().string());
  // A stage dumps its first step again: the previous stage's last, handed out already.
  for (auto& [step, frames] : index_lammps_dump_steps(files)) {
    if (last_indexed_ && step <= *last_indexed_) continue;
    waiting_[step] = frames;
    last_indexed_ = step;
  }
  for (const std::string& f : files) {
    const bool waits = std::any_of(waiting_.begin(), waiting_.end(), [&](const auto& w) {
      return (w.second.particles && w.second.particles->path == f) || (w.second.contacts && w.second.contacts->path == f);
    });
    if (!waits) fs::remove(f);
  }
  next_state(out);
  run_steps_ += steps;
  ++measure_stages_;
  return work;
}

MeasurementFrame LammpsEngine::take_step(std::map<std::int64_t, LammpsDumpStep>::iterator step, bool contacts) {
  MeasurementFrame frame = read_lammps_step(scene_, step->first, step->second, contacts);
  for (const auto& index : {step->second.particles, step->second.contacts})
    if (index) fs::remove(index->path);
  waiting_.erase(step);
  return frame;
}

MeasurementFrame LammpsEngine::measurement_start() {
  measure_start_ = since_tilt_;
  const std::int64_t sample_steps = std::max<std::int64_t>(1, lammps_steps(scene_.run.sample_interval, dt()));
  total_steps_ = lammps_steps(double(scene_.run.sets) * scene_.run.set_time, dt());
  chunk_steps_ = sample_steps * static_cast<std::int64_t>(std::max<std::size_t>(1, options_.frames_per_run));
  unreported_ = run_measure_stage();
  if (waiting_.empty()) throw Error("lammps dumps: the first measure stage dumped no frame", ErrorKind::internal);
  return take_step(waiting_.begin(), false);
}

MeasuredWork LammpsEngine::measure(double duration, std::size_t set, const FrameSink& sample, const ObservationSink&) {
  MeasuredWork work = std::exchange(unreported_, MeasuredWork{});
  const std::int64_t begin = handed_steps_, end = handed_steps_ + lammps_steps(duration, dt());
  const bool contacts = measurement_needs_contacts(scene_);
  std::size_t samples = 0;
  while (true) {
    for (; !waiting_.empty() && waiting_.begin()->first <= end; ++samples) sample(take_step(waiting_.begin(), contacts));
    if (run_steps_ >= end || run_steps_ >= total_steps_) break;
    const MeasuredWork stage = run_measure_stage();
    work.seconds += stage.seconds, work.particle_steps += stage.particle_steps;
  }
  if (samples == 0)
    throw Error("lammps dumps: no frame in averaging set " + std::to_string(set + 1) + " (steps " + std::to_string(begin) +
                "–" + std::to_string(end) + ")");
  handed_steps_ = end;
  since_tilt_ += double(end - begin) * dt();
  return work;
}

void LammpsEngine::finish(io::Profiles& profiles) {
  profiles.provenance.threads = options_.ranks;
  profiles.measurement_notes["engine"] = version_.empty() ? "lammps" : version_;
  profiles.measurement["ranks"] = options_.ranks;
  profiles.measurement["frames_left_out"] = double(waiting_.size());
  while (!waiting_.empty()) {
    for (const auto& index : {waiting_.begin()->second.particles, waiting_.begin()->second.contacts})
      if (index) fs::remove(index->path);
    waiting_.erase(waiting_.begin());
  }
}

}  // namespace granflow::dem
