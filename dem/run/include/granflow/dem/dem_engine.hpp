#pragma once
// What the run schedule (run_schedule.hpp) asks of a DEM engine. The native engine
// (native_engine.hpp: a Simulation stepped in this process) and the LAMMPS driver
// (lammps_engine.hpp: staged lmp runs) implement it; the schedule decides how long each stretch is,
// the engine advances its particles and shows them as observations and frames.
#include <cstddef>
#include <functional>

#include "granflow/dem/bumpy_base.hpp"
#include "granflow/dem/measurement_frame.hpp"
#include "granflow/dem/steady_state.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::dem {

using ObservationSink = std::function<void(const FlowObservation&)>;
using FrameSink = std::function<void(const MeasurementFrame&)>;

// What advancing through a measured stretch cost, for the run's particle-steps per second.
struct MeasuredWork {
  double seconds = 0.0;         // wall time spent stepping
  double particle_steps = 0.0;  // steps × flowing particles
};

class DemEngine {
 public:
  virtual ~DemEngine() = default;

  virtual double time() const = 0;  // simulated
  virtual double dt() const = 0;
  virtual const BumpyBase& base() const = 0;

  // Settles the channel untilted (unless the engine starts from a settled state) and tilts it to β.
  virtual void settle_and_tilt() = 0;
  // Advances by duration, handing every observation of the flow (each observation interval) to observe.
  virtual void flow(double duration, const ObservationSink& observe) = 0;
  // The state that starts the measurement (particles only: it fixes the bins and the q6 cut-off).
  virtual MeasurementFrame measurement_start() = 0;
  // Advances by duration within averaging set `set`, handing every sample (each sample interval)
  // to sample, and to observe the flow's observation at the samples where the engine makes one.
  virtual MeasuredWork measure(double duration, std::size_t set, const FrameSink& sample,
                               const ObservationSink& observe) = 0;
  // A stage or a set has ended (the native engine writes its checkpoint here).
  virtual void stage_done() {}
  // The engine's own entries of the profiles: its threads or ranks, its name and version.
  virtual void finish(io::Profiles& profiles) = 0;
};

}  // namespace granflow::dem
