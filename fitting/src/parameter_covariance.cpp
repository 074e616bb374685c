#include "parameter_covariance.hpp"

#include <Eigen/QR>
#include <limits>

namespace granflow::fitting {

std::optional<Eigen::MatrixXd> parameter_covariance(const Eigen::MatrixXd& J) {
  const Eigen::Index n = J.rows(), m = J.cols();
  if (m == 0 || n < m) return std::nullopt;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(J.rows(), J.cols());
  qr.setThreshold(20.0 * static_cast<double>(n + m) * std::numeric_limits<double>::epsilon());
  qr.compute(J);
  if (qr.rank() < m) return std::nullopt;
  const auto R = qr.matrixR().topLeftCorner(m, m).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd R_inverse = R.solve(Eigen::MatrixXd::Identity(m, m));
  const Eigen::MatrixXd C_pivoted = R_inverse * R_inverse.transpose();
  return Eigen::MatrixXd(qr.colsPermutation() * C_pivoted * qr.colsPermutation().transpose());
}

}  // namespace granflow::fitting
