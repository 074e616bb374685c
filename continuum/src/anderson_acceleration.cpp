#include "granflow/continuum/anderson_acceleration.hpp"

#include <Eigen/QR>

namespace granflow::continuum {

bool AndersonAcceleration::restart() {
  const bool had_history = !dx_.empty();
  dx_.clear();
  df_.clear();
  x_last_.resize(0);
  f_last_.resize(0);
  return had_history;
}

Eigen::VectorXd AndersonAcceleration::next(const Eigen::VectorXd& x, const Eigen::VectorXd& f) {
  if (f_last_.size() && f.norm() > f_last_.norm()) {  // the residual grew: restart from the plain step
    dx_.clear();
    df_.clear();
  } else if (x_last_.size()) {
    dx_.push_back(x - x_last_);
    df_.push_back(f - f_last_);
    if (static_cast<int>(dx_.size()) > depth_) {
      dx_.pop_front();
      df_.pop_front();
    }
  }
  x_last_ = x;
  f_last_ = f;
  Eigen::VectorXd step = x + damping_ * f;  // the plain (damped) iteration
  if (dx_.empty()) return step;
  const int m = static_cast<int>(df_.size());
  Eigen::MatrixXd DF(f.size(), m);
  for (int i = 0; i < m; ++i) DF.col(i) = df_[std::size_t(i)];
  // γ = argmin ‖f − ΔF γ‖₂
  const Eigen::VectorXd gamma = DF.colPivHouseholderQr().solve(f);
  // x + f − (ΔX + ΔF) γ
  for (int i = 0; i < m; ++i) step -= gamma[i] * (dx_[std::size_t(i)] + damping_ * df_[std::size_t(i)]);
  return step;
}

}  // namespace granflow::continuum
