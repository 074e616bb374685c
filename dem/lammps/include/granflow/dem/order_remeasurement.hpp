#pragma once
// The order maps of a profiles file measured again on particle snapshots of the run that made it
// (`granflow dem --snapshots`, or any LAMMPS particles dump of the same scene), so that a changed
// q6 rule reaches a finished run without running its DEM again. Everything else in the file
// (velocity, φ, stress, the sets' flow rates) stays as the run measured it.
//
//   frames   the snapshots whose time lies in one of the profile's sets, set k (from 1) covering
//            (t0 + (k − 1) T, t0 + k T], t0 = /measurement measurement_start, T = set_time;
//            a step dumped twice (a resumed run writes the frames past its checkpoint again, the
//            same ones) counts once.
//   cut-off  the scene's measure.q6_cutoff when it sets one; otherwise the centre of the trough of
//            the in-layer g(r) averaged over all those frames (first_minimum, q6.hpp):
//              ḡ(r) = (1/K) Σ_frames g_f(r),  r_c = first_minimum(ḡ).
//   maps     q6, q6_local, q6_excluded_fraction, their noise floors, q6_psi2,
//            q6_in_layer_neighbours and q6_3d of each set from its frames (CrossSectionAccumulator, the
//            run's own bins), then mean and standard deviation over the sets, as the run does.
// A frame's time is its "ITEM: TIME" when it has one (granflow writes it); a dump without it
// needs the run's checkpoint, whose step count and time fix t = t_c + (step − step_c) dt (the step
// count of older runs is not time/dt: their settling restarted it).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "granflow/io/profiles_file.hpp"

namespace granflow::dem {

// A step's time: t = time + (step − step_at_time) · dt.
struct StepClock {
  double time = 0.0;
  std::int64_t step_at_time = 0;
  double dt = 0.0;
  double time_of(std::int64_t step) const { return time + static_cast<double>(step - step_at_time) * dt; }
};
// The clock of a run from its checkpoint (/run time and steps, the scene's dt).
StepClock step_clock_of_checkpoint(const std::string& checkpoint_path);

struct OrderRemeasurement {
  io::Profiles profiles;                 // the input with the order maps replaced
  std::vector<std::size_t> frames_per_set;
  std::size_t frames_outside = 0;        // frames of the dumps outside every set
  double run_cutoff = 0.0;               // the cut-off the run measured with
};

// Called after each frame read: (frames read, frames in the sets).
using FrameProgress = std::function<void(std::size_t, std::size_t)>;

// The profiles with their order maps re-measured on the dumps' frames (above). Throws bad_input,
// naming the input, when the profile has no measurement window, a set has no frame, or a frame
// without a time comes without a clock.
OrderRemeasurement remeasure_order(const io::Profiles& profiles, const std::vector<std::string>& dumps,
                                   const std::optional<StepClock>& clock, const FrameProgress& progress = {});

}  // namespace granflow::dem
