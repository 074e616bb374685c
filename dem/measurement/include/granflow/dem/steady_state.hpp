#pragma once
// Detection of a steady state from the run's history of kinetic energy and flow rate.
// The test: over the last `window` time units, fit a straight line to each signal by least squares;
// the flow is steady when, for both, the fitted change over the window is small against the
// window's mean,
//   |slope| · window ≤ max_relative_drift · |mean| + absolute_floor,
// and the history is at least one window long. The absolute floor keeps a static bed (mean → 0)
// from never being called steady. Fluctuations do not trigger it by themselves: their effect on
// the slope falls as the window grows.
// How long a window: a flow relaxing as v∞(1 − e^{−t/τ}) passes the test when
// (W/τ) e^{−t/τ} ≤ ε, i.e. still ε τ/W short of v∞. The window must therefore be at least the
// relaxation time for the averages to be within ε of the steady state: the scene key
// run.steady_window, 100 time units by default (LAMMPS's μpw = 1e-4 flow at the paper's height
// accelerates for ~450 time units after the tilt).
#include <deque>
#include <optional>

namespace granflow::dem {

struct SteadyStateCriterion {
  double window = 100.0;             // time units (the scene's run.steady_window in a profile run)
  double max_relative_drift = 0.02;  // of the window mean, for both signals
  double kinetic_energy_floor = 1e-6;  // per particle, (m g d)
  double flow_velocity_floor = 1e-3;   // mass-averaged vx, √(g d)
};

struct FlowObservation {
  double time;
  double kinetic_energy;  // per particle
  double flow_velocity;   // mass-averaged downslope velocity (flow rate / (ρ_bulk A))
};

class SteadyStateDetector {
 public:
  explicit SteadyStateDetector(SteadyStateCriterion criterion) : criterion_(criterion) {}

  void add(const FlowObservation& observation);
  bool steady() const;
  // Relative drift of each signal over the last window (for progress and the profiles file).
  double kinetic_energy_drift() const;
  double flow_velocity_drift() const;

 private:
  double drift(double FlowObservation::*signal, double floor) const;
  SteadyStateCriterion criterion_;
  std::deque<FlowObservation> history_;
};

}  // namespace granflow::dem
