#include "granflow/dem/order_remeasurement.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "granflow/dem/checkpoint.hpp"
#include "granflow/dem/coarse_grain.hpp"
#include "granflow/dem/lammps_dump.hpp"
#include "granflow/dem/measurement_setup.hpp"
#include "granflow/dem/q6.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/standard_groups.hpp"

namespace granflow::dem {
namespace {

double measurement_value(const io::Profiles& profiles, const std::string& name) {
  const double value = profiles.measured(name, std::numeric_limits<double>::quiet_NaN());
  if (!std::isfinite(value))
    throw Error(profiles.scene.source + ": the profiles have no /measurement " + name +
                " (not the output of a granflow dem run?)");
  return value;
}

// The profile's measurement window: sets of set_time from measurement_start.
struct SetWindow {
  double start = 0.0, set_time = 0.0;
  std::size_t sets = 0;
  double tolerance = 0.0;  // half a time step: a frame at a set's end belongs to that set
  // The set (from 0) whose (start + k T, start + (k + 1) T] holds t, or nullopt.
  std::optional<std::size_t> set_of(double t) const {
    const double k = std::ceil((t - start - tolerance) / set_time) - 1.0;
    if (k < 0.0 || k >= static_cast<double>(sets)) return std::nullopt;
    return static_cast<std::size_t>(k);
  }
};

SetWindow set_window(const io::Profiles& profiles) {
  SetWindow w;
  w.start = measurement_value(profiles, "measurement_start");
  w.set_time = measurement_value(profiles, "set_time");
  w.sets = static_cast<std::size_t>(measurement_value(profiles, "sets"));
  w.tolerance = 0.5 * profiles.scene.run.dt;
  if (!(w.set_time > 0.0) || w.sets == 0)
    throw Error(profiles.scene.source + ": the profiles' /measurement has no sets to re-measure");
  return w;
}

// Every particles frame of the dumps by step; a step dumped again keeps its later copy.
std::map<std::int64_t, LammpsDumpFrameIndex> particle_frames(const std::vector<std::string>& dumps) {
  std::map<std::int64_t, LammpsDumpFrameIndex> frames;
  for (const std::string& path : dumps)
    for (const LammpsDumpFrameIndex& f : index_lammps_dump(path))
      if (f.kind == LammpsDumpKind::particles) frames[f.step] = f;
  return frames;
}

double frame_time(const LammpsDumpFrameIndex& f, const std::optional<StepClock>& clock) {
  if (f.time) return *f.time;
  if (!clock)
    throw Error(f.path + ":" + std::to_string(f.line) +
                ": the frame has no ITEM: TIME; give the run's checkpoint to turn its steps into times");
  return clock->time_of(f.step);
}

// ḡ(r) over the frames, on the bins of in_layer_pair_distribution.
InLayerPairDistribution mean_pair_distribution(const std::vector<MeasurementFrame>& frames, double layer_height,
                                               double diameter) {
  InLayerPairDistribution mean;
  for (const MeasurementFrame& frame : frames) {
    const InLayerPairDistribution g = in_layer_pair_distribution(frame, layer_height, 2.5 * diameter, 0.02 * diameter);
    if (mean.g.empty()) {
      mean = g;
    } else {
      for (std::size_t i = 0; i < g.g.size(); ++i) mean.g[i] += g.g[i];
    }
  }
  for (double& value : mean.g) value /= static_cast<double>(frames.size());
  return mean;
}

}  // namespace

StepClock step_clock_of_checkpoint(const std::string& checkpoint_path) {
  const io::Hdf5Reader in(checkpoint_path, kCheckpointFormat, kCheckpointVersion);
  StepClock clock;
  clock.time = in.read_number("/run", "time");
  clock.step_at_time = in.read_integer("/run", "steps");
  if (!in.has("/scene")) throw Error(checkpoint_path + ": the checkpoint has no /scene (its time step is unknown)");
  clock.dt = io::read_scene_group(in).run.dt;
  return clock;
}

OrderRemeasurement remeasure_order(const io::Profiles& profiles, const std::vector<std::string>& dumps,
                                   const std::optional<StepClock>& clock, const FrameProgress& progress) {
  const io::Scene& scene = profiles.scene;
  const SetWindow window = set_window(profiles);
  OrderRemeasurement out;
  out.profiles = profiles;
  out.run_cutoff = measurement_value(profiles, "q6_cutoff");
  out.frames_per_set.assign(window.sets, 0);

  // 1. The frames inside the sets, each with its set.
  std::vector<LammpsDumpFrameIndex> chosen;
  std::vector<std::size_t> set_of_frame;
  for (const auto& [step, index] : particle_frames(dumps)) {
    const std::optional<std::size_t> set = window.set_of(frame_time(index, clock));
    if (!set) {
      ++out.frames_outside;
      continue;
    }
    chosen.push_back(index);
    set_of_frame.push_back(*set);
    ++out.frames_per_set[*set];
  }
  for (std::size_t k = 0; k < window.sets; ++k)
    if (out.frames_per_set[k] == 0)
      throw Error("remeasure: no snapshot frame in set " + std::to_string(k + 1) + " of " + scene.source + " (" +
                  std::to_string(window.start + double(k) * window.set_time) + " to " +
                  std::to_string(window.start + double(k + 1) * window.set_time) + ")");
  std::vector<MeasurementFrame> frames;
  for (const LammpsDumpFrameIndex& index : chosen) {
    frames.push_back(read_lammps_frame(scene, index, nullptr));
    if (progress) progress(frames.size(), chosen.size());
  }

  // 2. The cut-off: the scene's, or the trough of ḡ(r) over all the frames.
  double cutoff = scene.measure.q6_cutoff;
  std::string source = "scene";
  if (!(cutoff > 0.0)) {
    const double d = scene.particles.diameter;
    cutoff = first_minimum(mean_pair_distribution(frames, scene.measure.q6_layer_height, d), d);
    source = "centre of the trough of the smoothed in-layer g(r) in [1.15 d, 1.6 d], g(r) averaged over " +
             std::to_string(frames.size()) + " snapshot frames";
  }

  // 3. The order maps of each set on the run's own bins, then over the sets.
  const BinGrid grid = measurement_grid(scene, (static_cast<double>(profiles.ny()) - 0.5) * scene.measure.bin_dy);
  CoarseGrainOptions options = coarse_grain_options(scene, cutoff);
  options.fields = {"q6", "q6_local"};
  std::vector<SetFields> sets;
  for (std::size_t k = 0; k < window.sets; ++k) {
    CrossSectionAccumulator accumulator(grid, options);
    for (std::size_t f = 0; f < frames.size(); ++f)
      if (set_of_frame[f] == k) accumulator.add_sample(frames[f]);
    sets.push_back(accumulator.finish());
  }
  const io::Profiles order = combine_sets(grid, sets);
  // The accumulator asked for q6 alone returns the order maps and nothing else (finish_order).
  for (const auto& [name, mean] : order.mean) {
    out.profiles.mean[name] = mean;
    out.profiles.std[name] = order.std.at(name);
  }
  out.profiles.measurement["q6_cutoff"] = cutoff;
  out.profiles.measurement["q6_cutoff_of_the_run"] = out.run_cutoff;
  out.profiles.measurement["q6_frames"] = static_cast<double>(frames.size());
  out.profiles.measurement_notes["q6_cutoff_source"] = source;
  out.profiles.measurement_notes["q6_measured_on"] = "snapshot frames";
  return out;
}

}  // namespace granflow::dem
