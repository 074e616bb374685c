// Anderson acceleration (continuum/anderson_acceleration.hpp) on a linear fixed point
// x = M x + b whose plain iteration contracts slowly (spectral radius 0.95): the accelerated
// iterates reach the same fixed point, to 1e-10, in a fraction of the plain iteration's passes
// (depth m ≥ dimension: the multisecant step is exact after m + 1 passes for a linear map).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "granflow/continuum/anderson_acceleration.hpp"

namespace granflow::continuum {
namespace {

struct LinearMap {
  Eigen::MatrixXd M;
  Eigen::VectorXd b;
  Eigen::VectorXd residual(const Eigen::VectorXd& x) const { return M * x + b - x; }
  Eigen::VectorXd fixed_point() const {
    return (Eigen::MatrixXd::Identity(b.size(), b.size()) - M).lu().solve(b);
  }
};

LinearMap slow_map() {
  const int n = 4;
  Eigen::MatrixXd Q = Eigen::MatrixXd(Eigen::MatrixXd::Random(n, n)).householderQr().householderQ();
  Eigen::VectorXd eigenvalues(n);
  eigenvalues << 0.95, 0.9, -0.5, 0.2;
  return {Q * eigenvalues.asDiagonal() * Q.transpose(), Eigen::VectorXd::LinSpaced(n, 1.0, 2.0)};
}

int passes_to(const LinearMap& map, int depth, double tolerance, Eigen::VectorXd& x) {
  AndersonAcceleration acceleration(depth, 1.0);
  x = Eigen::VectorXd::Zero(map.b.size());
  for (int pass = 1; pass <= 2000; ++pass) {
    const Eigen::VectorXd f = map.residual(x);
    if (f.norm() < tolerance) return pass;
    x = depth > 0 ? acceleration.next(x, f) : Eigen::VectorXd(x + f);
  }
  return -1;
}

TEST(AndersonAcceleration, ReachesTheFixedPointInAFractionOfThePlainPasses) {
  const LinearMap map = slow_map();
  Eigen::VectorXd plain, accelerated;
  const int n_plain = passes_to(map, 0, 1e-10, plain);
  const int n_accelerated = passes_to(map, 5, 1e-10, accelerated);
  ASSERT_GT(n_plain, 0);
  ASSERT_GT(n_accelerated, 0);
  EXPECT_LT((accelerated - map.fixed_point()).norm(), 1e-9);
  EXPECT_LT((plain - map.fixed_point()).norm(), 1e-8);
  EXPECT_LE(n_accelerated, 10) << "exact after m + 1 passes, m = 4 directions";
  EXPECT_GT(n_plain, 300) << "0.95^n < 1e-10 needs n ≈ 450";
}

TEST(AndersonAcceleration, WithoutHistoryIsTheDampedPlainStep) {
  AndersonAcceleration acceleration(5, 0.5);
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 1.0), f = Eigen::VectorXd::LinSpaced(3, 0.1, 0.3);
  EXPECT_EQ(acceleration.next(x, f), Eigen::VectorXd(x + 0.5 * f));
  // a residual that grew restarts: the plain step again
  const Eigen::VectorXd x2 = x + 0.5 * f, f2 = 2.0 * f;
  EXPECT_EQ(acceleration.next(x2, f2), Eigen::VectorXd(x2 + 0.5 * f2));
  // and so does restart(), which says whether there was a history to forget
  EXPECT_FALSE(acceleration.restart());
  const Eigen::VectorXd x3 = x2 + 0.5 * f2;
  EXPECT_EQ(acceleration.next(x3, f), Eigen::VectorXd(x3 + 0.5 * f));  // the first after a restart
  acceleration.next(x3 + 0.5 * f, 0.5 * f);
  EXPECT_TRUE(acceleration.restart());
}

// Damped, the same fixed point (the damping changes the path, not the limit).
TEST(AndersonAcceleration, DampedReachesTheSameFixedPoint) {
  const LinearMap map = slow_map();
  AndersonAcceleration acceleration(5, 0.5);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(map.b.size());
  int pass = 0;
  for (; pass < 100 && map.residual(x).norm() >= 1e-10; ++pass) x = acceleration.next(x, map.residual(x));
  EXPECT_LT(pass, 20);
  EXPECT_LT((x - map.fixed_point()).norm(), 1e-9);
}

}  // namespace
}  // namespace granflow::continuum
