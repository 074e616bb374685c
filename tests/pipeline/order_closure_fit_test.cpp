// The order closure's fit (pipeline/order_closure_fit.hpp): its analytic Jacobian against central
// differences, and the recovery of known parameters from maps the closure itself made, exactly
// without noise and within the noise's reach with it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "granflow/io/error.hpp"
#include "granflow/io/scene.hpp"
#include "granflow/pipeline/order_closure_fit.hpp"

namespace granflow::pipeline {
namespace {

// A profile of height H (φ = 0.58 below, 0 above: the free surface at H) with an empty q6 map.
io::Profiles flat_profile(double wall_friction, double H = 30.0, double W = 10.0) {
  io::Profiles p;
  p.scene = io::parse_scene("[channel]\nwidth = " + std::to_string(W) + "\nwall_friction = " +
                                std::to_string(wall_friction) + "\n[particles]\ncount = 4000\n",
                            "synthetic.toml");
  const int ny = int(H) + 4, nz = int(W);
  p.y = Eigen::VectorXd::LinSpaced(ny, 0.5, ny - 0.5);
  p.z = Eigen::VectorXd::LinSpaced(nz, -0.5 * W + 0.5, 0.5 * W - 0.5);
  io::SectionMap phi(ny, nz);
  for (int j = 0; j < ny; ++j) phi.row(j).setConstant(p.y[j] < H ? 0.58 : 0.0);
  p.mean["phi"] = phi;
  p.mean["q6"] = io::SectionMap::Zero(ny, nz);
  p.steady_state = io::SteadyState::reached;
  return p;
}

// Its q6 map set to the closure's at θ (the residuals against a zero map are the model), plus noise.
void set_closure_map(io::Profiles& p, const std::array<double, 4>& theta, double noise, std::mt19937& rng) {
  const Eigen::VectorXd model = order_map_residuals(p, "synthetic", theta).r;
  std::normal_distribution<double> normal(0.0, noise);
  io::SectionMap& q6 = p.mean["q6"];
  int b = 0;
  for (int j = 0; j < q6.rows() && b < model.size(); ++j)
    for (int k = 0; k < q6.cols(); ++k) q6(j, k) = model[b++] + (noise > 0 ? normal(rng) : 0.0);
}

TEST(OrderClosureFit, JacobianMatchesCentralDifferences) {
  io::Profiles p = flat_profile(0.1);
  std::mt19937 rng(3);
  set_closure_map(p, {0.1, 0.9, 1.2, 20.0}, 0.05, rng);
  const std::array<double, 4> theta = {0.07, 0.85, 1.5, 15.0};
  const OrderMapResiduals at = order_map_residuals(p, "synthetic", theta);
  for (int i = 0; i < 4; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(theta[i]));
    std::array<double, 4> up = theta, down = theta;
    up[i] += h;
    down[i] -= h;
    const Eigen::VectorXd central =
        (order_map_residuals(p, "synthetic", up).r - order_map_residuals(p, "synthetic", down).r) / (2 * h);
    EXPECT_LT((at.J.col(i) - central).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, central.cwiseAbs().maxCoeff()))
        << "parameter " << i;
  }
}

TEST(OrderClosureFit, RecoversTheParametersOfItsOwnMaps) {
  const std::array<double, 4> truth = {0.06, 0.93, 1.4, 22.0};
  std::mt19937 rng(11);
  for (double noise : {0.0, 0.03}) {
    std::vector<io::Profiles> profiles;
    for (double mu : {0.0001, 0.03, 0.06, 0.1, 0.15}) {  // more scenes than parameters: clustered errors
      profiles.push_back(flat_profile(mu));
      set_closure_map(profiles.back(), truth, noise, rng);
    }
    std::vector<const io::Profiles*> pointers;
    std::vector<std::string> sources;
    for (const auto& p : profiles) pointers.push_back(&p), sources.push_back("synthetic_" + std::to_string(sources.size()) + ".h5");
    const OrderClosureFit fit = fit_order_closure(pointers, sources);
    const std::array<double, 4> got = {fit.closure.q_disordered, fit.closure.q_wall, fit.closure.length_0,
                                       fit.closure.length_per_wall_friction};
    // without noise: the truth to the solver's tolerance; with σ = 0.03 on ~1500 bins the
    // parameters move by ~σ/√n times the conditioning: 0.01 in q, 5 % in ℓ0 and ℓ1
    const std::array<double, 4> tolerance = noise == 0.0 ? std::array<double, 4>{1e-6, 1e-6, 1e-5, 1e-4}
                                                         : std::array<double, 4>{0.01, 0.01, 0.07, 1.1};
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], truth[i], tolerance[i]) << "noise " << noise << ", parameter " << i;
    EXPECT_NEAR(fit.summary.rms, noise, 0.1 * noise + 1e-7);
    EXPECT_EQ(fit.summary.scenes.size(), 5u);
    if (noise > 0) {
      for (int i = 0; i < 4; ++i) EXPECT_GT(fit.summary.standard_error[i], 0.0) << "parameter " << i;
    }
  }
}

TEST(OrderClosureFit, NeedsTwoWallFrictions) {
  io::Profiles a = flat_profile(0.1), b = flat_profile(0.1);
  EXPECT_THROW(fit_order_closure({&a, &b}, {"a.h5", "b.h5"}), Error);
}

}  // namespace
}  // namespace granflow::pipeline
