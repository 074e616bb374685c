#include "granflow/dem/set_trend.hpp"

#include <cmath>
#include <limits>

namespace granflow::dem {

double student_t_975(int dof) {
  static constexpr double table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228};
  if (dof < 1) return std::numeric_limits<double>::infinity();
  if (dof <= 10) return table[dof - 1];
  return 1.96 + 2.5 / double(dof);
}

SetTrend set_trend(const Eigen::VectorXd& values) {
  SetTrend trend;
  const Eigen::Index n = values.size();
  if (n < 2) return trend;
  const Eigen::VectorXd k = Eigen::VectorXd::LinSpaced(n, 0.0, double(n - 1));
  const Eigen::VectorXd dk = k.array() - k.mean();
  const double mean = values.mean();
  const double skk = dk.squaredNorm();
  const double slope = dk.dot(values) / skk;
  trend.relative_change = slope * double(n - 1) / std::abs(mean);
  trend.t_statistic = std::numeric_limits<double>::quiet_NaN();
  if (n < 3) return trend;
  const Eigen::VectorXd residual = values.array() - mean - slope * dk.array();
  const double slope_error = std::sqrt(residual.squaredNorm() / double(n - 2) / skk);
  trend.tested = true;
  trend.t_statistic = slope / slope_error;
  trend.significant = std::abs(trend.t_statistic) > student_t_975(int(n - 2));
  return trend;
}

void record_set_trend(io::Profiles& p) {
  if (p.set_flow_rate.size() == 0 || !p.set_flow_rate.allFinite()) return;
  const SetTrend trend = set_trend(p.set_flow_rate);
  p.measurement["set_flow_rate_change"] = trend.relative_change;
  if (trend.tested) p.measurement["set_flow_rate_t"] = trend.t_statistic;
  p.measurement_notes["set_trend"] = !trend.tested      ? "untested (fewer than 3 sets)"
                                     : trend.significant ? "drifting (flow rate trend over the sets, 95 %)"
                                                         : "none";
}

}  // namespace granflow::dem
