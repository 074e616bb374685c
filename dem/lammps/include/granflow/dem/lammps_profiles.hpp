#pragma once
// Profiles from LAMMPS dumps (lammps_dump.hpp), measured exactly as run_profiles measures the
// native engine: the first particles frame is the state that starts the measurement (it fixes the
// bins and the q6 cut-off: measurement_setup.hpp); every later frame is a sample, of set k when
// its time since the first lies in (k·set_time, (k+1)·set_time] (native samples end each sample
// interval); CrossSectionAccumulator per set; mean and standard deviation over the sets.
// Frames may come in several calls (the staged LAMMPS run coarse-grains each chunk of dumps and
// deletes it); a frame of a step already seen is skipped (a restarted run dumps its first step
// again). Frames after the last set are left out and counted.
#include <optional>
#include <string>
#include <vector>

#include "granflow/dem/coarse_grain.hpp"
#include "granflow/dem/measurement_setup.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {

class LammpsDumpMeasurement {
 public:
  explicit LammpsDumpMeasurement(const io::Scene& scene);

  // Adds every frame of these dump files, in timestep order (files in any order).
  void add_dumps(const std::vector<std::string>& paths);
  // The profiles; throws bad_input if the frames do not cover sets × set_time.
  io::Profiles finish();

 private:
  void add_sample(const MeasurementFrame& frame, std::int64_t step);

  io::Scene scene_;
  bool contacts_;
  std::int64_t set_steps_;
  std::optional<std::int64_t> first_step_, last_step_;
  MeasurementSetup setup_;
  std::optional<BinGrid> grid_;
  std::optional<CrossSectionAccumulator> accumulator_;
  std::int64_t current_set_ = 0;
  std::vector<SetFields> sets_;
  std::size_t left_out_ = 0;
};

}  // namespace granflow::dem
