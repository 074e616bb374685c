#include "granflow/dem/steady_state.hpp"

#include <cmath>
#include <limits>

namespace granflow::dem {

void SteadyStateDetector::add(const FlowObservation& observation) {
  history_.push_back(observation);
  // Keep one window (plus the observation that starts it).
  while (history_.size() > 2 && history_[1].time <= observation.time - criterion_.window) history_.pop_front();
}

// |slope| · window / (|mean| + floor/max_relative_drift): ≤ max_relative_drift means steady.
double SteadyStateDetector::drift(double FlowObservation::*signal, double floor) const {
  if (history_.size() < 3 || history_.back().time - history_.front().time < criterion_.window)
    return std::numeric_limits<double>::infinity();
  double n = double(history_.size()), st = 0.0, sv = 0.0;
  for (const auto& o : history_) st += o.time, sv += o.*signal;
  double t_mean = st / n, v_mean = sv / n, stt = 0.0, stv = 0.0;
  for (const auto& o : history_) {
    stt += (o.time - t_mean) * (o.time - t_mean);
    stv += (o.time - t_mean) * (o.*signal - v_mean);
  }
  double slope = stv / stt;  // least-squares slope
  return std::abs(slope) * criterion_.window / (std::abs(v_mean) + floor / criterion_.max_relative_drift);
}

double SteadyStateDetector::kinetic_energy_drift() const {
  return drift(&FlowObservation::kinetic_energy, criterion_.kinetic_energy_floor);
}
double SteadyStateDetector::flow_velocity_drift() const {
  return drift(&FlowObservation::flow_velocity, criterion_.flow_velocity_floor);
}

bool SteadyStateDetector::steady() const {
  return kinetic_energy_drift() <= criterion_.max_relative_drift &&
         flow_velocity_drift() <= criterion_.max_relative_drift;
}

}  // namespace granflow::dem
