// The hand-written derivatives of the fit: each law's gradient against central finite
// differences, the residual against the law of rheology.hpp, the one-bin Ceres block, and the
// normal-equations block against the n-row problem it stands for.
#include "law_residuals.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

#include "granflow/fitting/rheology.hpp"
#include "normal_equations_residuals.hpp"
#include "point_residual.hpp"

namespace granflow::fitting {
namespace {

WeightedPoint point(double I, double value, double s) { return {I, std::log(I), value, 1.0 / s}; }

// Bins over three decades of I around I0, with values off the law.
std::vector<WeightedPoint> points(double base) {
  std::vector<WeightedPoint> p;
  for (int i = 0; i < 25; ++i) {
    const double I = 0.002 * std::pow(10.0, 3.0 * i / 24.0);
    p.push_back(point(I, base + 0.01 * std::sin(3.0 * i), 0.004 + 0.001 * (i % 3)));
  }
  return p;
}

// Central differences with step h θ_k: truncation O(h²) ≈ 1e-10 relative, rounding ε/h ≈ 1e-11.
template <class Law>
void expect_gradient_matches_finite_differences(const std::array<double, 3>& theta) {
  for (const WeightedPoint& p : points(0.5)) {
    double d[3];
    Law::residual(p, theta.data(), d);
    for (std::size_t k = 0; k < 3; ++k) {
      const double h = 1e-5 * theta[k];
      std::array<double, 3> up = theta, down = theta;
      up[k] += h, down[k] -= h;
      const double fd = (Law::residual(p, up.data(), nullptr) - Law::residual(p, down.data(), nullptr)) / (2 * h);
      EXPECT_NEAR(d[k], fd, 1e-7 * std::max(1.0, std::abs(fd))) << "I = " << p.I << ", parameter " << k;
    }
  }
}

TEST(LawResiduals, FrictionGradientMatchesFiniteDifferences) {
  expect_gradient_matches_finite_differences<FrictionLaw>({0.38, 0.35, 0.59});
  expect_gradient_matches_finite_differences<FrictionLaw>({0.1, 1.3, 0.004});
}

TEST(LawResiduals, VolumeFractionGradientMatchesFiniteDifferences) {
  expect_gradient_matches_finite_differences<VolumeFractionLaw>({0.59, 0.18, 1.18});
  expect_gradient_matches_finite_differences<VolumeFractionLaw>({0.7, 0.6, 0.3});
}

TEST(LawResiduals, ResidualsAreTheWhitenedDistanceToTheLaws) {
  const WeightedPoint p = point(0.3, 0.45, 0.01);
  const double mu[3] = {0.38, 0.35, 0.59}, phi[3] = {0.59, 0.18, 1.18};
  EXPECT_NEAR(FrictionLaw::residual(p, mu, nullptr), (0.45 - friction_coefficient(0.3, 0.38, 0.73, 0.59)) / 0.01, 1e-12);
  EXPECT_NEAR(VolumeFractionLaw::residual(p, phi, nullptr), (0.45 - volume_fraction(0.3, 0.59, 0.18, 1.18)) / 0.01,
              1e-12);
}

TEST(LawResiduals, PointResidualIsTheLawsResidualAndGradient) {
  const WeightedPoint p = point(0.05, 0.6, 0.004);
  const PointResidual<VolumeFractionLaw> block(p);
  const double phi_max = 0.59, a = 0.18, b = 1.18;
  const double* parameters[3] = {&phi_max, &a, &b};
  double r, j0, j1, j2;
  double* jacobians[3] = {&j0, &j1, &j2};
  ASSERT_TRUE(block.Evaluate(parameters, &r, jacobians));
  const double theta[3] = {phi_max, a, b};
  double d[3];
  EXPECT_EQ(r, VolumeFractionLaw::residual(p, theta, d));
  EXPECT_EQ(j0, d[0]);
  EXPECT_EQ(j1, d[1]);
  EXPECT_EQ(j2, d[2]);
}

// The four residuals ρ and their reported Jacobian [R; 0] reproduce, to rounding, the cost rᵀr,
// the gradient Jᵀr and the Gauss–Newton matrix JᵀJ of the bins, computed here row by row.
template <class Law>
void expect_normal_equations_of_the_bins(const std::vector<WeightedPoint>& bins, std::array<double, 3> theta) {
  const NormalEquationsResiduals<Law> block(bins.data(), static_cast<int>(bins.size()));
  Eigen::MatrixXd J(bins.size(), 3);
  Eigen::VectorXd r(bins.size());
  for (std::size_t i = 0; i < bins.size(); ++i) {
    double d[3];
    r(static_cast<Eigen::Index>(i)) = Law::residual(bins[i], theta.data(), d);
    for (int k = 0; k < 3; ++k) J(static_cast<Eigen::Index>(i), k) = d[k];
  }
  const double* parameters[3] = {&theta[0], &theta[1], &theta[2]};
  for (int repeat = 0; repeat < 2; ++repeat) {  // the second answer comes from the memo
    Eigen::Vector4d rho;
    Eigen::Matrix<double, 4, 3> Jc;
    std::array<std::array<double, 4>, 3> columns;
    double* jacobians[3] = {columns[0].data(), columns[1].data(), columns[2].data()};
    ASSERT_TRUE(block.Evaluate(parameters, rho.data(), jacobians));
    for (int k = 0; k < 3; ++k)
      for (int row = 0; row < 4; ++row) Jc(row, k) = columns[static_cast<std::size_t>(k)][static_cast<std::size_t>(row)];
    EXPECT_NEAR(rho.squaredNorm(), r.squaredNorm(), 1e-12 * r.squaredNorm());
    const Eigen::Vector3d g = J.transpose() * r, gc = Jc.transpose() * rho;
    const Eigen::Matrix3d M = J.transpose() * J, Mc = Jc.transpose() * Jc;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(gc(k), g(k), 1e-10 * std::sqrt(M(k, k)) * r.norm()) << k;
      for (int l = 0; l < 3; ++l) EXPECT_NEAR(Mc(k, l), M(k, l), 1e-12 * std::sqrt(M(k, k) * M(l, l))) << k << l;
    }
  }
}

TEST(NormalEquationsResiduals, CarryTheCostGradientAndGaussNewtonMatrixOfTheBins) {
  expect_normal_equations_of_the_bins<FrictionLaw>(points(0.5), {0.38, 0.35, 0.59});
  expect_normal_equations_of_the_bins<FrictionLaw>(points(0.5), {0.1, 1.3, 0.004});
  expect_normal_equations_of_the_bins<VolumeFractionLaw>(points(0.58), {0.59, 0.18, 1.18});
  expect_normal_equations_of_the_bins<VolumeFractionLaw>(points(0.58), {0.7, 0.6, 0.3});
}

// The gradient the block reports, [R; 0]ᵀρ, is the derivative of the cost ½|ρ(θ)|² that Ceres
// minimises: central differences of the cost.
TEST(NormalEquationsResiduals, ReportedGradientIsTheDerivativeOfTheCost) {
  const std::vector<WeightedPoint> bins = points(0.58);
  const NormalEquationsResiduals<VolumeFractionLaw> block(bins.data(), static_cast<int>(bins.size()));
  auto cost = [&](std::array<double, 3> t) {
    const double* parameters[3] = {&t[0], &t[1], &t[2]};
    Eigen::Vector4d rho;
    block.Evaluate(parameters, rho.data(), nullptr);
    return 0.5 * rho.squaredNorm();
  };
  const std::array<double, 3> theta = {0.62, 0.25, 0.9};
  const double* parameters[3] = {&theta[0], &theta[1], &theta[2]};
  Eigen::Vector4d rho;
  std::array<std::array<double, 4>, 3> columns;
  double* jacobians[3] = {columns[0].data(), columns[1].data(), columns[2].data()};
  ASSERT_TRUE(block.Evaluate(parameters, rho.data(), jacobians));
  for (std::size_t k = 0; k < 3; ++k) {
    double gradient = 0.0;
    for (std::size_t row = 0; row < 4; ++row) gradient += columns[k][row] * rho(static_cast<Eigen::Index>(row));
    const double h = 1e-5 * theta[k];
    std::array<double, 3> up = theta, down = theta;
    up[k] += h, down[k] -= h;
    const double fd = (cost(up) - cost(down)) / (2 * h);
    EXPECT_NEAR(gradient, fd, 1e-6 * std::abs(fd)) << k;
  }
}

// A law whose data do not determine a parameter (a = 0 makes ∂r/∂b vanish): the block stays
// finite, with the cost of the bins and a zero row in R for the missing direction.
TEST(NormalEquationsResiduals, RankDeficientBinsGiveAFiniteBlock) {
  const std::vector<WeightedPoint> bins = points(0.58);
  const NormalEquationsResiduals<VolumeFractionLaw> block(bins.data(), static_cast<int>(bins.size()));
  const std::array<double, 3> theta = {0.6, 0.0, 1.0};
  const double* parameters[3] = {&theta[0], &theta[1], &theta[2]};
  Eigen::Vector4d rho;
  std::array<std::array<double, 4>, 3> columns;
  double* jacobians[3] = {columns[0].data(), columns[1].data(), columns[2].data()};
  ASSERT_TRUE(block.Evaluate(parameters, rho.data(), jacobians));
  double rr = 0.0;
  for (const WeightedPoint& p : bins) rr += std::pow(VolumeFractionLaw::residual(p, theta.data(), nullptr), 2);
  EXPECT_NEAR(rho.squaredNorm(), rr, 1e-12 * rr);
  for (std::size_t k = 0; k < 3; ++k)
    for (double v : columns[k]) EXPECT_TRUE(std::isfinite(v));
  for (double v : columns[2]) EXPECT_EQ(v, 0.0);  // ∂/∂b: nothing
}

}  // namespace
}  // namespace granflow::fitting
