#pragma once
#include <Eigen/Core>
#include <optional>

namespace granflow::fitting {

// Covariance of least-squares parameters from the whitened Jacobian J (n × m, n ≥ m) at the
// minimum, C = (JᵀJ)⁻¹, without forming JᵀJ (whose condition number is that of J squared):
// column-pivoted Householder QR, J P = Q R, gives JᵀJ = P RᵀR Pᵀ and
//
//   C = P R⁻¹ R⁻ᵀ Pᵀ.
//
// J is numerically rank deficient (a parameter the data do not determine) when a pivot of R is
// at most 20 (n + m) ε times the first, |R_00| = max_j ‖J_j‖ (SuiteSparseQR's default rank
// tolerance); then there is no covariance and the result is empty.
std::optional<Eigen::MatrixXd> parameter_covariance(const Eigen::MatrixXd& J);

}  // namespace granflow::fitting
