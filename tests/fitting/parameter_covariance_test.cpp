// The covariance of the fit from the whitened Jacobian: (JᵀJ)⁻¹, and none for a rank-deficient J.
#include "parameter_covariance.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace granflow::fitting {
namespace {

Eigen::MatrixXd jacobian() {
  Eigen::MatrixXd J(40, 4);
  for (int i = 0; i < 40; ++i) {
    const double x = 0.05 * i;
    J.row(i) << 1.0, x, 1e3 * x * x, std::exp(-x);  // columns of very different scales
  }
  return J;
}

TEST(ParameterCovariance, IsTheInverseOfTheGaussNewtonMatrix) {
  const Eigen::MatrixXd J = jacobian();
  const std::optional<Eigen::MatrixXd> C = parameter_covariance(J);
  ASSERT_TRUE(C.has_value());
  const Eigen::MatrixXd identity = *C * (J.transpose() * J);
  EXPECT_LT((identity - Eigen::MatrixXd::Identity(4, 4)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((*C - C->transpose()).cwiseAbs().maxCoeff(), 1e-12 * C->cwiseAbs().maxCoeff());
}

TEST(ParameterCovariance, RankDeficientJacobianHasNone) {
  Eigen::MatrixXd J = jacobian();
  J.col(2) = 2.0 * J.col(0) - J.col(1);  // a combination of parameters the data do not see
  EXPECT_FALSE(parameter_covariance(J).has_value());
  J = jacobian();
  J.col(3).setZero();  // a parameter nothing depends on
  EXPECT_FALSE(parameter_covariance(J).has_value());
  EXPECT_FALSE(parameter_covariance(Eigen::MatrixXd::Ones(2, 3)).has_value());  // fewer rows than parameters
}

}  // namespace
}  // namespace granflow::fitting
