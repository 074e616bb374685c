#pragma once
// Whether the averaging sets drift: a straight line fitted by least squares to one number per set
// (the flow rate) against the set index k = 0 … n−1,
//   slope b = Σ(k − k̄)(v_k − v̄) / Σ(k − k̄)²,  standard error s_b = s / √Σ(k − k̄)²,
// with s² the residual variance on n − 2 degrees of freedom. The trend is significant when
// |b| > t_{0.975, n−2} s_b: a steady flow whose sets scatter independently is called drifting in
// 5 % of runs; a transient whose change over the sets is large against their scatter is caught.
#include <Eigen/Core>

#include "granflow/io/profiles_file.hpp"

namespace granflow::dem {

struct SetTrend {
  double relative_change = 0.0;  // fitted change from the first to the last set, over the mean
  double t_statistic = 0.0;      // b / s_b (NaN with fewer than three sets)
  bool tested = false;           // at least three sets
  bool significant = false;
};

SetTrend set_trend(const Eigen::VectorXd& values);

// Writes the trend of the profiles' set flow rates into /measurement: set_flow_rate_change,
// set_flow_rate_t and the note set_trend = none / drifting / untested; nothing without the rates.
void record_set_trend(io::Profiles& profiles);

// Student's t quantile t_{0.975, dof}: exact table to 10 degrees of freedom, then
// 1.96 + 2.5/dof (within 0.002 of the exact values up to 30 and beyond).
double student_t_975(int dof);

}  // namespace granflow::dem
