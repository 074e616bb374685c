// granflow remeasure PROFILES.h5 DUMP... -o OUT.h5 [--checkpoint CHECKPOINT.h5]: the order maps
// (q6 and its diagnostics) of a finished run measured again on its particle snapshots with the
// current q6 rule, the cut-off from g(r) averaged over the snapshots (dem/order_remeasurement.hpp);
// every other field is the run's own. It prints the cut-offs and how the q6 map moved.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "duration_text.hpp"
#include "granflow/dem/order_remeasurement.hpp"
#include "granflow/io/output_path.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/io/provenance.hpp"

namespace granflow::cli {
namespace {

struct RemeasureOptions {
  std::string profiles_path;
  std::vector<std::string> dumps;
  std::string checkpoint_path;
  std::string output_path;
};

// Frames read, rate and ETA, one line rewritten in place on a terminal.
dem::FrameProgress frame_progress() {
  if (!isatty(STDERR_FILENO)) return {};
  const auto start = std::chrono::steady_clock::now();
  return [start](std::size_t done, std::size_t total) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = double(done) / std::max(elapsed, 1e-9);
    std::fprintf(stderr, "\rremeasure: frame %zu/%zu  %.1f frames/s  ETA %s   ", done, total, rate,
                 duration_text(double(total - done) / rate).c_str());
    if (done == total) std::fprintf(stderr, "\n");
  };
}

// Mean of |q6_new − q6_old| and the largest change over the bins where both are measured.
struct MapChange {
  double mean = 0.0, largest = 0.0;
  std::size_t bins = 0;
};
MapChange q6_change(const io::Profiles& before, const io::Profiles& after) {
  const io::SectionMap& a = before.field("q6");
  const io::SectionMap& b = after.field("q6");
  MapChange change;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index k = 0; k < a.cols(); ++k) {
      if (!std::isfinite(a(i, k)) || !std::isfinite(b(i, k))) continue;
      const double d = std::abs(b(i, k) - a(i, k));
      change.mean += d;
      change.largest = std::max(change.largest, d);
      ++change.bins;
    }
  if (change.bins > 0) change.mean /= double(change.bins);
  return change;
}

void run_remeasure(const RemeasureOptions& options, const Invocation& invocation) {
  std::vector<std::string> inputs = options.dumps;
  inputs.push_back(options.profiles_path);
  if (!options.checkpoint_path.empty()) inputs.push_back(options.checkpoint_path);
  io::check_output_file(options.output_path, inputs);
  const io::Profiles profiles = io::read_profiles(options.profiles_path);
  std::optional<dem::StepClock> clock;
  if (!options.checkpoint_path.empty()) clock = dem::step_clock_of_checkpoint(options.checkpoint_path);
  dem::OrderRemeasurement r = dem::remeasure_order(profiles, options.dumps, clock, frame_progress());
  const io::Provenance by = io::make_provenance(invocation.argc, invocation.argv);
  r.profiles.measurement_notes["q6_remeasured_by"] = by.command_line + " (granflow " + by.version + ", " + by.created + ")";
  io::write_profiles(options.output_path, r.profiles);

  std::string per_set;
  for (std::size_t n : r.frames_per_set) per_set += (per_set.empty() ? "" : ", ") + std::to_string(n);
  const MapChange change = q6_change(profiles, r.profiles);
  std::printf("granflow remeasure: wrote %s: q6 of %zu sets from %s frames (%zu outside the sets), cut-off %.3f "
              "(the run's %.3f); q6 moved by %.3f on average, at most %.3f, over %zu bins\n",
              options.output_path.c_str(), r.frames_per_set.size(), per_set.c_str(), r.frames_outside,
              r.profiles.measurement.at("q6_cutoff"), r.run_cutoff, change.mean, change.largest, change.bins);
}

}  // namespace

void add_remeasure_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<RemeasureOptions>();
  CLI::App* cmd = app.add_subcommand(
      "remeasure", "Measure a finished run's q6 maps again on its particle snapshots, the cut-off from their mean g(r)");
  cmd->add_option("profiles", options->profiles_path, "Profiles file of the run (HDF5)")->required();
  cmd->add_option("dumps", options->dumps,
                  "The run's snapshot frames (LAMMPS text dumps: granflow dem --snapshots, or dump custom)")
      ->required();
  cmd->add_option("--checkpoint", options->checkpoint_path,
                  "The run's checkpoint, to turn the steps of frames without ITEM: TIME into times");
  cmd->add_option("-o,--output", options->output_path, "Profiles file to write (HDF5)")->required();
  cmd->callback([options, invocation] { run_remeasure(*options, invocation); });
}

}  // namespace granflow::cli
