#include "normal_equations_residuals.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace granflow::fitting {

template <class Law>
bool NormalEquationsResiduals<Law>::Evaluate(double const* const* parameters, double* residuals,
                                             double** jacobians) const {
  const std::array<double, 3> theta = {parameters[0][0], parameters[1][0], parameters[2][0]};
  if (theta != theta_) compute(theta);
  for (int row = 0; row < 4; ++row) residuals[row] = rho_[static_cast<std::size_t>(row)];
  if (jacobians)
    for (std::size_t k = 0; k < 3; ++k) {
      if (!jacobians[k]) continue;
      for (std::size_t row = 0; row < 3; ++row) jacobians[k][row] = R_[row][k];
      jacobians[k][3] = 0.0;
    }
  return true;
}

template <class Law>
void NormalEquationsResiduals<Law>::compute(const std::array<double, 3>& theta) const {
  // One pass: rᵀr, g = Jᵀr and the upper triangle of M = JᵀJ.
  double rr = 0.0, g0 = 0.0, g1 = 0.0, g2 = 0.0, m00 = 0.0, m01 = 0.0, m02 = 0.0, m11 = 0.0, m12 = 0.0, m22 = 0.0;
  for (int i = 0; i < count_; ++i) {
    double d[3];
    const double r = Law::residual(points_[i], theta.data(), d);
    rr += r * r;
    g0 += r * d[0], g1 += r * d[1], g2 += r * d[2];
    m00 += d[0] * d[0], m01 += d[0] * d[1], m02 += d[0] * d[2];
    m11 += d[1] * d[1], m12 += d[1] * d[2], m22 += d[2] * d[2];
  }
  Eigen::Matrix3d M;
  M << m00, m01, m02, m01, m11, m12, m02, m12, m22;
  const Eigen::Vector3d g(g0, g1, g2);

  Eigen::Vector3d s;  // S = diag(s), s_k = M_kk^−½ (0 for a zero column)
  for (int k = 0; k < 3; ++k) s(k) = M(k, k) > 0.0 ? 1.0 / std::sqrt(M(k, k)) : 0.0;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(s.asDiagonal() * M * s.asDiagonal());
  const Eigen::PermutationMatrix<3> P(ldlt.transpositionsP());
  const Eigen::Vector3d z = ldlt.matrixL().solve(P * (s.asDiagonal() * g));  // L⁻¹ P S g
  Eigen::Vector3d root_D, rho1;
  for (int k = 0; k < 3; ++k) {
    const double D = ldlt.vectorD()(k);
    root_D(k) = D > 1e-14 ? std::sqrt(D) : 0.0;
    rho1(k) = root_D(k) > 0.0 ? z(k) / root_D(k) : 0.0;
  }
  const double rho1_squared = rho1.squaredNorm();
  if (rho1_squared > rr) rho1 *= std::sqrt(rr / rho1_squared);  // rounding only: keep |ρ|² = rᵀr
  for (int k = 0; k < 3; ++k) rho_[static_cast<std::size_t>(k)] = rho1(k);
  rho_[3] = std::sqrt(std::max(0.0, rr - rho1.squaredNorm()));

  Eigen::Vector3d s_inverse;
  for (int k = 0; k < 3; ++k) s_inverse(k) = s(k) > 0.0 ? 1.0 / s(k) : 0.0;
  const Eigen::Matrix3d L_transpose = ldlt.matrixL().transpose();
  const Eigen::Matrix3d R = root_D.asDiagonal() * L_transpose * P * s_inverse.asDiagonal();
  for (int row = 0; row < 3; ++row)
    for (int k = 0; k < 3; ++k) R_[static_cast<std::size_t>(row)][static_cast<std::size_t>(k)] = R(row, k);
  theta_ = theta;
}

template class NormalEquationsResiduals<FrictionLaw>;
template class NormalEquationsResiduals<VolumeFractionLaw>;

}  // namespace granflow::fitting
