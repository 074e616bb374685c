#include "granflow/dem/lammps_profiles.hpp"

#include "granflow/dem/lammps_deck.hpp"
#include "granflow/dem/lammps_dump.hpp"
#include "granflow/io/error.hpp"

namespace granflow::dem {

LammpsDumpMeasurement::LammpsDumpMeasurement(const io::Scene& scene)
    : scene_(scene),
      contacts_(measurement_needs_contacts(scene)),
      set_steps_(lammps_steps(scene.run.set_time, scene.run.dt)) {}

void LammpsDumpMeasurement::add_dumps(const std::vector<std::string>& paths) {
  for (const auto& [step, frames] : index_lammps_dump_steps(paths)) {
    if (last_step_ && step <= *last_step_) continue;
    const MeasurementFrame frame = read_lammps_step(scene_, step, frames, contacts_ && first_step_);
    if (!first_step_) {
      first_step_ = step;
      setup_ = measurement_setup(scene_, frame);
      grid_ = measurement_grid(scene_, setup_.bin_height);
      accumulator_.emplace(*grid_, coarse_grain_options(scene_, setup_.q6_cutoff));
    } else {
      add_sample(frame, step);
    }
    last_step_ = step;
  }
}

void LammpsDumpMeasurement::add_sample(const MeasurementFrame& frame, std::int64_t step) {
  // Set k holds the samples of (k·S, (k+1)·S] steps after the first frame.
  const std::int64_t set = (step - *first_step_ - 1) / set_steps_;
  if (set >= scene_.run.sets) {
    ++left_out_;
    return;
  }
  while (current_set_ < set) {
    if (accumulator_->samples() == 0)
      throw Error("lammps dumps: no frame in averaging set " + std::to_string(current_set_ + 1) + " (steps " +
                  std::to_string(*first_step_ + current_set_ * set_steps_) + "–" +
                  std::to_string(*first_step_ + (current_set_ + 1) * set_steps_) + ")");
    sets_.push_back(accumulator_->finish());
    accumulator_->reset();
    ++current_set_;
  }
  accumulator_->add_sample(frame);
}

io::Profiles LammpsDumpMeasurement::finish() {
  const std::int64_t needed = scene_.run.sets * set_steps_;
  const std::int64_t covered = first_step_ && last_step_ ? *last_step_ - *first_step_ : 0;
  if (!first_step_ || covered < needed || accumulator_->samples() == 0)
    throw Error("lammps dumps: the frames cover " + std::to_string(double(covered) * scene_.run.dt) +
                " time units after the first, the scene's " + std::to_string(scene_.run.sets) + " sets of " +
                std::to_string(scene_.run.set_time) + " need " + std::to_string(double(needed) * scene_.run.dt));
  sets_.push_back(accumulator_->finish());
  accumulator_->reset();
  io::Profiles p = combine_sets(*grid_, sets_);
  p.scene = scene_;
  p.measurement["measurement_start"] = double(*first_step_) * scene_.run.dt;
  record_measurement_setup(scene_, setup_, p);
  p.measurement["frames_left_out"] = double(left_out_);
  p.measurement_notes["engine"] = "lammps";
  return p;
}

}  // namespace granflow::dem
