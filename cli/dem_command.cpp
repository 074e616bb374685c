// granflow dem SCENE.toml -o OUT.h5: simulate the channel scene with DEM.
//
// Stages: build the scene (bumpy base, N particles) from its seed; settle untilted; tilt to β;
// flow for settle_time + sets·set_time, checkpointing every --checkpoint-every time units to
// OUT.h5.checkpoint.h5 (resume with --resume); write the final state to OUT.h5 atomically,
// with /scene and /provenance. (Until the measurement issue lands, OUT.h5 is the final state
// in the checkpoint format; the coarse-grained profiles will replace it.)
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "commands.hpp"
#include "granflow/dem/checkpoint.hpp"
#include "granflow/dem/settling.hpp"
#include "granflow/dem/simulation.hpp"
#include "granflow/dem/snapshot.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/provenance.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::cli {
namespace {

struct DemOptions {
  std::string scene_path;
  std::string output_path;
  int threads = 0;
  bool resume = false;
  double snapshot_every = 0.0;
  double checkpoint_every = 50.0;
};

std::string duration_text(double seconds) {
  if (!(seconds >= 0.0) || std::isinf(seconds)) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

// One self-overwriting status line on a terminal; nothing otherwise.
dem::ProgressCallback terminal_progress(double total_end_time) {
  if (!isatty(STDERR_FILENO)) return {};
  return [total_end_time](const dem::Progress& p) {
    std::fprintf(stderr, "\r%-9s t = %.1f / %.1f  %.3g particle-steps/s  ETA %s  KE %.4g  Q %.4g   ", p.stage.c_str(),
                 p.time, p.stage == "flowing" ? total_end_time : p.end_time, p.particle_steps_per_second,
                 duration_text(p.eta_seconds).c_str(), p.kinetic_energy, p.flow_rate);
    std::fflush(stderr);
  };
}

void run_dem(const DemOptions& options, const Invocation& invocation) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  const io::Scene scene = io::read_scene_file(options.scene_path);
  if (!(options.checkpoint_every > 0.0))
    throw Error("dem: --checkpoint-every must be positive (got " + std::to_string(options.checkpoint_every) + ")");
  if (options.snapshot_every < 0.0)
    throw Error("dem: --snapshots must be positive (got " + std::to_string(options.snapshot_every) + ")");
  const std::filesystem::path output(options.output_path);
  if (!output.parent_path().empty() && !std::filesystem::is_directory(output.parent_path()))
    throw Error(options.output_path + ": the output folder does not exist");
  const std::string checkpoint_path = options.output_path + ".checkpoint.h5";
  const std::string snapshot_path = options.output_path + ".snapshots.dump";
  const double beta = io::inclination_rad(scene.channel);
  const double flow_duration = scene.run.settle_time + static_cast<double>(scene.run.sets) * scene.run.set_time;

  std::optional<dem::Simulation> sim;
  double flow_start = 0.0;
  if (options.resume) {
    if (!std::filesystem::exists(checkpoint_path))
      throw Error(checkpoint_path + ": no checkpoint to resume from");
    dem::LoadedCheckpoint loaded = dem::read_checkpoint(checkpoint_path, options.threads);
    if (!loaded.scene || io::scene_to_toml(*loaded.scene) != io::scene_to_toml(scene))
      throw Error(checkpoint_path + ": the checkpoint is of a different scene than " + options.scene_path);
    if (!loaded.labels.count("flow_start_time")) throw Error(checkpoint_path + ": the checkpoint has no flow start time");
    flow_start = std::stod(loaded.labels.at("flow_start_time"));
    sim.emplace(std::move(loaded.simulation));
  } else {
    sim.emplace(dem::Simulation::channel(scene, options.threads));
    dem::settle_untilted(*sim, {}, terminal_progress(0.0));
    sim->set_gravity(dem::gravity_at_inclination(beta));
    flow_start = sim->time();
  }
  const double end_time = flow_start + flow_duration;
  dem::CheckpointExtras extras;
  extras.scene = &scene;
  char exact[64];  // the start time with full precision
  std::snprintf(exact, sizeof exact, "%.17g", flow_start);
  extras.labels = {{"stage", "flowing"}, {"flow_start_time", exact}};

  const auto progress = terminal_progress(end_time);
  auto snapshot = [&](const dem::Simulation& s) { dem::append_snapshot(snapshot_path, s); };
  const auto flow_wall_start = Clock::now();
  const std::int64_t flow_steps_start = sim->step_count();
  while (sim->time() < end_time - 0.5 * sim->model().dt) {
    const double chunk = std::min(options.checkpoint_every, end_time - sim->time());
    sim->advance(chunk, "flowing", progress, 1.0, options.snapshot_every,
                 options.snapshot_every > 0.0 ? std::function<void(const dem::Simulation&)>(snapshot) : nullptr);
    dem::write_checkpoint(checkpoint_path, *sim, extras);
  }
  const double flow_wall = std::chrono::duration<double>(Clock::now() - flow_wall_start).count();
  if (progress) std::fprintf(stderr, "\n");

  io::Provenance provenance = io::make_provenance(invocation.argc, invocation.argv);
  provenance.threads = sim->threads();
  provenance.particle_steps_per_second =
      flow_wall > 0.0 ? static_cast<double>(sim->step_count() - flow_steps_start) * static_cast<double>(sim->particles().size()) / flow_wall : 0.0;
  provenance.wall_time_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  extras.provenance = &provenance;
  dem::write_checkpoint(options.output_path, *sim, extras);
  std::printf("granflow dem: wrote %s: %zu particles on a %zu-sphere base (packing fraction %.3f, slice %.3f), "
              "t = %.2f, %.3g particle-steps/s on %d thread%s, wall time %s\n",
              options.output_path.c_str(), sim->particles().size(), sim->base().size(), sim->base().bed_packing_fraction,
              sim->base().slice_packing_fraction, sim->time(), provenance.particle_steps_per_second, sim->threads(), sim->threads() == 1 ? "" : "s",
              duration_text(provenance.wall_time_seconds).c_str());
}

}  // namespace

void add_dem_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<DemOptions>();
  CLI::App* dem = app.add_subcommand("dem", "Simulate the channel scene with DEM and write coarse-grained profiles");
  dem->add_option("scene", options->scene_path, "Scene file (TOML)")->required();
  dem->add_option("-o,--output", options->output_path, "Profiles file to write (HDF5)")->required();
  dem->add_option("--threads", options->threads, "OpenMP threads (0: all cores)");
  dem->add_flag("--resume", options->resume, "Resume from the checkpoint beside the output (OUTPUT.checkpoint.h5)");
  dem->add_option("--snapshots", options->snapshot_every,
                  "Append a particle snapshot (LAMMPS text dump, OUTPUT.snapshots.dump) every this many time units");
  dem->add_option("--checkpoint-every", options->checkpoint_every,
                  "Simulated time between checkpoints (default 50)");
  dem->callback([options, invocation] { run_dem(*options, invocation); });
}

}  // namespace granflow::cli
