#pragma once
// The LAMMPS driver as an engine of the run schedule (dem_engine.hpp): each request runs stages of
// the deck (lammps_deck.hpp) with lammps_stages.hpp, each stage continuing from the restart file
// the previous one wrote, in the work folder.
//   settle_and_tilt     the settle stage on the scene's initial state, or none for a given settled
//                       state (its data file is read by the first flow stage: read_data 1);
//   flow                one flow stage; its observations (KE/N and vx every observation interval,
//                       times from the tilt: LAMMPS resets its clock there) go to the schedule;
//   measurement_start   the first measure stage, which resets the clock: its step-0 dump;
//   measure             the frames of the requested stretch, from dumps of measure stages.
// LAMMPS writes its whole deck up front and runs each stage as a process, so the measure stages
// are runs of at most frames_per_run samples over the whole sets × set_time, whatever the set
// boundaries: a stage may run past the stretch asked for, and its later frames wait (as dump
// files) for the next request. A consumed frame's dumps are deleted, so the disk holds at most one
// stage's dumps; frames past the last set are counted (frames_left_out) and deleted at the end.
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "granflow/dem/dem_engine.hpp"
#include "granflow/dem/lammps_dump.hpp"
#include "granflow/dem/lammps_run.hpp"
#include "granflow/dem/lammps_stages.hpp"
#include "granflow/dem/simulation.hpp"

namespace granflow::dem {

class LammpsEngine final : public DemEngine {
 public:
  // Writes the work folder (deck, data file of the initial state) and empties its dumps.
  LammpsEngine(const io::Scene& scene, const LammpsRunOptions& options);

  double time() const override { return tilt_time_ + since_tilt_; }
  double dt() const override { return scene_.run.dt; }
  const BumpyBase& base() const override { return initial_->base(); }
  void settle_and_tilt() override;
  void flow(double duration, const ObservationSink& observe) override;
  MeasurementFrame measurement_start() override;
  MeasuredWork measure(double duration, std::size_t set, const FrameSink& sample, const ObservationSink& observe) override;
  void finish(io::Profiles& profiles) override;

 private:
  // Runs one stage, counting its wall time and steps for the progress rate.
  std::string run_stage(const std::string& name, const LammpsVariables& vars, std::int64_t steps);
  // The state variables of the next stage, and the restart it leaves for the one after.
  LammpsVariables state_variables() const;
  void next_state(const std::string& restart);
  // Runs the next measure stage and indexes its dumps (a step already seen is dropped).
  MeasuredWork run_measure_stage();
  // Reads a waiting step's frame, deletes its dumps and forgets it.
  MeasurementFrame take_step(std::map<std::int64_t, LammpsDumpStep>::iterator step, bool contacts);
  void report(const std::string& stage, double time, double end_time) const;

  const io::Scene& scene_;
  const LammpsRunOptions& options_;
  LammpsStages stages_;
  std::optional<Simulation> channel_;  // the scene's initial state when none is given
  const Simulation* initial_;
  std::string folder_;
  double total_mass_ = 0.0;
  double stage_seconds_ = 0.0, stage_particle_steps_ = 0.0;  // over the stages so far
  FlowObservation last_{0.0, 0.0, 0.0};                      // the last observed flow
  std::string state_;                                        // what the next stage reads
  double tilt_time_ = 0.0, since_tilt_ = 0.0;
  std::int64_t observed_step_ = 0;  // a flow stage prints its first step too: the tilt, or the last one's end
  int flow_stages_ = 0;
  // The measurement: steps from its start, in measure stages of at most chunk_steps_.
  double measure_start_ = 0.0;  // since the tilt
  std::int64_t total_steps_ = 0, chunk_steps_ = 0, run_steps_ = 0, handed_steps_ = 0;
  int measure_stages_ = 0;
  std::optional<std::int64_t> last_indexed_;
  std::map<std::int64_t, LammpsDumpStep> waiting_;  // dumped steps not yet handed out
  MeasuredWork unreported_;                         // the first stage's, until the first set
  std::string version_;
};

}  // namespace granflow::dem
