#pragma once
// What a profile measurement fixes on the state that starts it, whichever engine made the
// particles (the native run_profiles and the LAMMPS dumps share it):
//   bins   from the base top y = 0 up to the flow top (the highest particle surface) + bin_dy;
//   q6     cut-off from the scene, or the centre of the trough of that state's smoothed in-layer
//          g(r) in [1.15 d, 1.6 d] (first_minimum in q6.hpp);
// and the coarse-graining options the scene asks for.
#include <string>

#include "granflow/dem/coarse_grain.hpp"
#include "granflow/dem/measurement_frame.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {

struct MeasurementSetup {
  double bin_height = 0.0;
  double q6_cutoff = 0.0;
  std::string q6_cutoff_source;  // "scene" or "centre of the trough of the smoothed in-layer g(r) ..."
};

// The setup for a measurement that starts from `start` (its particles; contacts are not used).
MeasurementSetup measurement_setup(const io::Scene& scene, const MeasurementFrame& start);
// The scene's cross-section bins up to bin_height.
BinGrid measurement_grid(const io::Scene& scene, double bin_height);
// The scene's fields, q6 rule (with the given cut-off), shear-rate scheme and diameter.
CoarseGrainOptions coarse_grain_options(const io::Scene& scene, double q6_cutoff);
// Whether the scene's fields need the contacts (a stress field is asked for).
bool measurement_needs_contacts(const io::Scene& scene);
// The setup's attributes of /measurement: set_time, sample_interval, q6_cutoff and its source.
void record_measurement_setup(const io::Scene& scene, const MeasurementSetup& setup, io::Profiles& profiles);

}  // namespace granflow::dem
