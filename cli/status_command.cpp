// granflow status CHECKPOINT.h5...: where each checkpointed `granflow dem` run is — its stage, the
// simulated time and the time since the tilt, the sets done, the wait left for the steady state,
// the mass-averaged vx now and one steady-state window earlier, and the drifts the steady-state
// test compares with its threshold (dem/profile_run.hpp: read_run_status). For runs in the
// background over several days; nothing is changed.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "duration_text.hpp"
#include "table_cell.hpp"
#include "granflow/dem/profile_run.hpp"

namespace granflow::cli {
namespace {

void print_status(const std::vector<std::string>& paths) {
  std::vector<dem::RunStatus> runs;  // all read first: a bad file is the only line printed
  for (const std::string& path : paths) runs.push_back(dem::read_run_status(path));
  std::printf("%-44s %-10s %8s %8s %5s %9s %9s %8s %8s %7s %7s %8s\n", "run", "stage", "t", "tilt +", "sets",
              "steady at", "wait left", "vx", "vx -W", "drift v", "drift K", "wall");
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const dem::RunStatus& s = runs[r];
    // The run's name: its profiles file's stem (the checkpoint's own name if it is not named as one).
    const std::string profiles = dem::profiles_path_of_checkpoint(paths[r]);
    const std::string name = std::filesystem::path(profiles.empty() ? paths[r] : profiles).stem().string();
    const std::string sets = std::to_string(s.sets_done) + "/" + std::to_string(s.scene.run.sets);
    std::printf("%-44s %-10s %8.1f %8s %5s %9s %9s %8s %8s %7s %7s %8s\n", name.c_str(), dem::run_stage_name(s.stage).c_str(), s.time,
                table_cell(s.time - s.tilt_time, "%.1f").c_str(), sets.c_str(),
                table_cell(s.steady_time - s.tilt_time, "%.1f").c_str(), table_cell(s.wait_left, "%.1f").c_str(),
                table_cell(s.flow_velocity, "%.3g").c_str(), table_cell(s.flow_velocity_window_ago, "%.3g").c_str(),
                table_cell(100 * s.flow_velocity_drift, "%.1f%%").c_str(),
                table_cell(100 * s.kinetic_energy_drift, "%.1f%%").c_str(), duration_text(s.wall_seconds).c_str());
  }
  if (!runs.empty())
    std::printf("tilt +: time since the tilt; vx -W: one steady-state window (run.steady_window) earlier; the "
                "steady-state test passes when both drifts are at most %.0f%%\n",
                100 * runs.front().max_relative_drift);
}

}  // namespace

void add_status_command(CLI::App& app, const Invocation&) {
  auto paths = std::make_shared<std::vector<std::string>>();
  CLI::App* status = app.add_subcommand("status", "Show where checkpointed granflow dem runs are (stage, time, steady-state drift)");
  status->add_option("checkpoints", *paths, "Checkpoint files (PROFILES.h5.checkpoint.h5)")->required();
  status->callback([paths] { print_status(*paths); });
}

}  // namespace granflow::cli
