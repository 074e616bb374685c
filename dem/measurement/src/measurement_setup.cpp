#include "granflow/dem/measurement_setup.hpp"

#include <algorithm>

#include "granflow/dem/q6.hpp"

namespace granflow::dem {

MeasurementSetup measurement_setup(const io::Scene& scene, const MeasurementFrame& start) {
  MeasurementSetup setup;
  double top = 0.0;
  for (std::size_t i = 0; i < start.size(); ++i) top = std::max(top, start.position[i].y + 0.5 * start.diameter[i]);
  setup.bin_height = top + scene.measure.bin_dy;
  if (scene.measure.q6_cutoff > 0.0) {
    setup.q6_cutoff = scene.measure.q6_cutoff;
    setup.q6_cutoff_source = "scene";
  } else {
    // One frame is all there is when the bins are fixed (the accumulator needs the cut-off
    // from the first sample on), so the rule reads the trough of a smoothed g(r), not its first dip.
    const double d = scene.particles.diameter;
    setup.q6_cutoff = first_minimum(
        in_layer_pair_distribution(start, scene.measure.q6_layer_height, 2.5 * d, 0.02 * d), d);
    setup.q6_cutoff_source = "centre of the trough of the smoothed in-layer g(r) in [1.15 d, 1.6 d]";
  }
  return setup;
}

BinGrid measurement_grid(const io::Scene& scene, double bin_height) {
  return BinGrid::make(scene.channel.length, scene.channel.width, bin_height, scene.measure.bin_dy,
                       scene.measure.bin_dz, scene.measure.fine_dy);
}

CoarseGrainOptions coarse_grain_options(const io::Scene& scene, double q6_cutoff) {
  CoarseGrainOptions o;
  o.fields.insert(scene.measure.fields.begin(), scene.measure.fields.end());
  o.q6_rule = {q6_cutoff, scene.measure.q6_layer_height};
  o.forward_shear_rate = scene.measure.shear_rate_scheme == io::ShearRateScheme::forward;
  o.diameter = scene.particles.diameter;
  return o;
}

bool measurement_needs_contacts(const io::Scene& scene) {
  return scene.measure.fields.empty() ||
         FieldNeeds::for_fields({scene.measure.fields.begin(), scene.measure.fields.end()}).stress;
}

void record_measurement_setup(const io::Scene& scene, const MeasurementSetup& setup, io::Profiles& profiles) {
  profiles.measurement["set_time"] = scene.run.set_time;
  profiles.measurement["sample_interval"] = scene.run.sample_interval;
  profiles.measurement["q6_cutoff"] = setup.q6_cutoff;
  profiles.measurement_notes["q6_cutoff_source"] = setup.q6_cutoff_source;
}

}  // namespace granflow::dem
