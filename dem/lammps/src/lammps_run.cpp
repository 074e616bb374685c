#include "granflow/dem/lammps_run.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <fcntl.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "granflow/dem/flow_history.hpp"
#include "granflow/dem/lammps_deck.hpp"
#include "granflow/dem/lammps_profiles.hpp"
#include "granflow/dem/set_trend.hpp"
#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream folders(path ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    const fs::path candidate = fs::path(folder.empty() ? "." : folder) / name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

LammpsSchedule schedule_of(const io::Scene& scene, double observation_interval) {
  LammpsSchedule s;
  s.observation_interval = observation_interval;
  s.transient_time = scene.run.settle_time;
  return s;
}

// What one LAMMPS run reported in its log: "Loop time of T on P procs for S steps with A atoms".
struct LoopTimes {
  std::vector<double> seconds;
  std::vector<std::int64_t> steps;
};

LoopTimes read_loop_times(const std::string& log) {
  LoopTimes t;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    double seconds = 0.0;
    int procs = 0;
    long long steps = 0;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %lld steps", &seconds, &procs, &steps) == 3) {
      t.seconds.push_back(seconds);
      t.steps.push_back(steps);
    }
  }
  return t;
}

// Runs one stage of the deck in the work folder; throws with LAMMPS's ERROR line if it fails.
class LammpsStages {
 public:
  LammpsStages(LammpsInstallation lammps, int ranks, std::string folder)
      : lammps_(std::move(lammps)), ranks_(ranks), folder_(std::move(folder)) {}

  // lmp -in in.granflow -var stage STAGE ... -log NAME.log, stdout and stderr to NAME.out.
  std::string run(const std::string& name, const std::vector<std::pair<std::string, std::string>>& vars) const {
    std::vector<std::string> args;
    if (ranks_ > 1) {
      args = {lammps_.mpirun, "-np", std::to_string(ranks_)};
      if (geteuid() == 0) args.push_back("--allow-run-as-root");  // Open MPI refuses root otherwise
    }
    args.push_back(lammps_.lmp);
    for (const char* a : {"-in", kLammpsDeckFile, "-screen", "none", "-nocite", "-log"}) args.push_back(a);
    args.push_back(name + ".log");
    for (const auto& [k, v] : vars) args.insert(args.end(), {"-var", k, v});
    const std::string out = (fs::path(folder_) / (name + ".out")).string();
    const int fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) throw Error(out + ": cannot write", ErrorKind::internal);
    const pid_t pid = fork();
    if (pid < 0) throw Error("lammps: cannot start " + lammps_.lmp, ErrorKind::internal);
    if (pid == 0) {
      if (chdir(folder_.c_str()) != 0) _exit(127);
      dup2(fd, STDOUT_FILENO), dup2(fd, STDERR_FILENO), close(fd);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fd);
    int status = 0;
    waitpid(pid, &status, 0);
    const std::string log = (fs::path(folder_) / (name + ".log")).string();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::string reason = "exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
      for (const std::string& file : {log, out}) {
        std::ifstream in(file);
        std::string line;
        while (std::getline(in, line))
          if (line.rfind("ERROR", 0) == 0) reason = line;
      }
      throw Error(log + ": LAMMPS stage '" + name + "' failed: " + reason, ErrorKind::internal);
    }
    return log;
  }

 private:
  LammpsInstallation lammps_;
  int ranks_;
  std::string folder_;
};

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

std::string lammps_version(const std::string& log) {
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  return line;  // "LAMMPS (29 Sep 2021 - Update 2)"
}

void write_work_folder(const io::Scene& scene, const Simulation& initial, const std::string& folder, int ranks) {
  fs::create_directories(fs::path(folder) / kLammpsDumpFolder);
  write_lammps_data((fs::path(folder) / kLammpsDataFile).string(), initial);
  const LammpsSchedule schedule = schedule_of(scene, LammpsRunOptions{}.observation_interval);
  const auto write = [&](const char* name, const std::string& text) {
    std::ofstream out(fs::path(folder) / name);
    out << text;
    if (!out.flush()) throw Error((fs::path(folder) / name).string() + ": cannot write");
  };
  write(kLammpsDeckFile, lammps_deck(scene, schedule));
  write(kLammpsRunScript, lammps_run_script(scene, schedule, ranks));
  fs::permissions(fs::path(folder) / kLammpsRunScript, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  write(kLammpsSceneFile, io::scene_to_toml(scene));
}

}  // namespace

LammpsInstallation find_lammps(int ranks) {
  LammpsInstallation found{on_path("lmp"), on_path("mpirun")};
  if (found.lmp.empty() || (ranks > 1 && found.mpirun.empty()))
    throw Error(std::string("dem --engine lammps: ") + (found.lmp.empty() ? "lmp" : "mpirun") +
                    " is not installed (make deps-lammps installs LAMMPS and Open MPI; --deck-only writes the deck "
                    "without running it)",
                ErrorKind::not_available);
  return found;
}

void write_lammps_work_folder(const io::Scene& scene, const std::string& folder, int ranks) {
  write_work_folder(scene, Simulation::channel(scene, 1), folder, ranks);
}

io::Profiles run_lammps_profiles(const io::Scene& scene, const LammpsRunOptions& options) {
  const auto wall_start = Clock::now();
  const LammpsInstallation lammps = find_lammps(options.ranks);
  const std::string folder = options.work_folder;
  if (options.settled && options.settled->particles().size() != std::size_t(scene.particles.count))
    throw Error("dem --engine lammps: the settled state has " + std::to_string(options.settled->particles().size()) +
                " particles, the scene " + std::to_string(scene.particles.count));
  std::optional<Simulation> channel;
  const Simulation& initial = options.settled ? *options.settled : channel.emplace(Simulation::channel(scene, 1));
  write_work_folder(scene, initial, folder, options.ranks);
  const fs::path dumps = fs::path(folder) / kLammpsDumpFolder;
  for (const auto& entry : fs::directory_iterator(dumps)) fs::remove(entry.path());
  const LammpsStages stages(lammps, options.ranks, folder);
  const double dt = scene.run.dt;
  // Progress, stage by stage (LAMMPS runs whole stages): simulated particle-steps per wall second
  // over the stages so far, the ETA of the current stage's end, and the last observed KE and flow
  // rate (Σ ½ m v² = N · KE per particle, Q = Σ m vx / Lx = M v̄x / Lx).
  const double particles = double(scene.particles.count);
  double total_mass = 0.0;
  for (std::size_t i = 0; i < initial.particles().size(); ++i) total_mass += initial.particles().mass[i];
  double stage_seconds = 0.0, stage_particle_steps = 0.0;
  FlowObservation last{0.0, 0.0, 0.0};
  const auto report = [&](const std::string& stage, double time, double end_time) {
    if (!options.progress) return;
    Progress p;
    p.stage = stage;
    p.time = time;
    p.end_time = end_time;
    p.particle_steps_per_second = stage_seconds > 0.0 ? stage_particle_steps / stage_seconds : 0.0;
    p.eta_seconds = p.particle_steps_per_second > 0.0 ? (end_time - time) / dt * particles / p.particle_steps_per_second : NAN;
    p.kinetic_energy = particles * last.kinetic_energy;
    p.flow_rate = total_mass * last.flow_velocity / scene.channel.length;
    options.progress(p);
  };
  const auto run_stage = [&](const std::string& name, const std::vector<std::pair<std::string, std::string>>& vars,
                             std::int64_t steps) {
    const auto t0 = Clock::now();
    std::string log = stages.run(name, vars);
    stage_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    stage_particle_steps += double(steps) * particles;
    return log;
  };

  // The state the next stage starts from: a restart the last stage wrote, or the settled state's
  // data file (read_data 1; its contact histories are zero, the native engine's are not).
  std::string state = options.settled ? kLammpsDataFile : "flow0.restart";
  const auto state_vars = [&]() -> std::vector<std::pair<std::string, std::string>> {
    return {{"state", state}, {"read_data", state == kLammpsDataFile ? "1" : "0"}};
  };
  const auto next_state = [&](const std::string& out) {
    if (state != kLammpsDataFile) fs::remove(fs::path(folder) / state);
    state = out;
  };

  // 1. Settle untilted, tilt (time 0 is the tilt from here on) — unless the state is settled.
  double settle_time = options.settled ? options.settled->time() : 0.0;
  if (!options.settled) {
    report("lammps settling", 0.0, 0.0);
    const std::string settle_log = stages.run("settle", {{"stage", "settle"}, {"state", kLammpsDataFile}, {"out", state}});
    const LoopTimes settle_loops = read_loop_times(settle_log);
    // soft runs at dt·dt_factor, the last (relaxation) at dt
    for (std::size_t k = 0; k < settle_loops.steps.size(); ++k)
      settle_time += double(settle_loops.steps[k]) * dt * (k + 1 < settle_loops.steps.size() ? SettleOptions{}.dt_factor : 1.0);
  }

  // 2. Transient: at least settle_time, then windows until steady or max_steady_wait is spent.
  SteadyStateCriterion criterion = options.steady;
  criterion.window = scene.run.steady_window;
  SteadyStateDetector detector(criterion);
  FlowHistory history;
  bool steady = false;
  double t = 0.0;
  std::int64_t observed_step = 0;  // a run prints its first step too: the tilt, or the last one's end
  int window = 0;
  const auto flow = [&](double duration) {
    const std::string out = "flow" + std::to_string(window + 1) + ".restart";
    const std::string observations = "observations" + std::to_string(window) + ".txt";
    const std::int64_t steps = lammps_steps(duration, dt);
    report("lammps transient", t, t + double(steps) * dt);
    auto vars = state_vars();
    vars.insert(vars.end(), {{"stage", "flow"}, {"out", out}, {"steps", std::to_string(steps)}, {"observations", observations}});
    run_stage("flow" + std::to_string(window), vars, steps);
    for (const FlowObservation& o : read_observations((fs::path(folder) / observations).string(), dt)) {
      const std::int64_t step = std::llround(o.time / dt);
      if (step <= observed_step) continue;
      observed_step = step;
      detector.add(o);
      history.add(o);
      last = o;
      steady = detector.steady();
    }
    next_state(out);
    t += double(steps) * dt;
    ++window;
  };
  const double earliest = scene.run.settle_time, latest = earliest + scene.run.max_steady_wait, half_step = 0.5 * dt;
  if (earliest > half_step) flow(earliest);
  while (!steady && t < latest - half_step) flow(std::min(criterion.window, latest - t));

  // 3. Measure in runs of at most frames_per_run samples, coarse-graining each run's dumps.
  LammpsDumpMeasurement measurement(scene);
  const std::int64_t sample_steps = std::max<std::int64_t>(1, lammps_steps(scene.run.sample_interval, dt));
  const std::int64_t total = lammps_steps(double(scene.run.sets) * scene.run.set_time, dt);
  const std::int64_t chunk = sample_steps * static_cast<std::int64_t>(std::max<std::size_t>(1, options.frames_per_run));
  double measure_seconds = 0.0, measure_steps = 0.0;
  std::string version;
  for (std::int64_t done = 0, run = 0; done < total; ++run) {
    const std::int64_t steps = std::min(chunk, total - done);
    const std::string out = "measure" + std::to_string(run + 1) + ".restart";
    report("lammps measuring", t + double(done) * dt, t + double(total) * dt);
    auto vars = state_vars();
    vars.insert(vars.end(), {{"stage", "measure"}, {"out", out}, {"steps", std::to_string(steps)}, {"reset_clock", run == 0 ? "1" : "0"}});
    const std::string log = run_stage("measure" + std::to_string(run), vars, steps);
    if (version.empty()) version = lammps_version(log);
    const LoopTimes loops = read_loop_times(log);
    for (std::size_t k = 0; k < loops.steps.size(); ++k)
      measure_seconds += loops.seconds[k], measure_steps += double(loops.steps[k]);
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(dumps)) files.push_back(entry.path().string());
    measurement.add_dumps(files);
    for (const std::string& f : files) fs::remove(f);
    next_state(out);
    done += steps;
  }

  io::Profiles p = measurement.finish();
  p.provenance = options.provenance;
  p.provenance.threads = options.ranks;
  p.provenance.wall_time_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  p.provenance.particle_steps_per_second =
      measure_seconds > 0.0 ? measure_steps * double(scene.particles.count) / measure_seconds : 0.0;
  p.steady_state = steady ? io::SteadyState::reached : io::SteadyState::not_reached;
  p.measurement_notes["engine"] = version.empty() ? "lammps" : version;
  p.measurement["steady_state_time"] = steady ? t : -1.0;
  p.measurement["tilt_time"] = settle_time;
  p.measurement["measurement_start"] = settle_time + t;
  p.measurement["ranks"] = options.ranks;
  p.measurement["base_bed_packing_fraction"] = initial.base().bed_packing_fraction;
  p.measurement["base_slice_packing_fraction"] = initial.base().slice_packing_fraction;
  p.history = history.series();  // the transient's observations (times after the tilt)
  record_set_trend(p);
  return p;
}

}  // namespace granflow::dem
