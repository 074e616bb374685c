// The order closure's fit (pipeline/order_closure_fit.hpp), in both forms: its analytic Jacobian
// against central differences, and the recovery of known parameters from maps the closure itself
// made, exactly without noise and within the noise's reach with it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "granflow/fitting/friction_measure.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/scene.hpp"
#include "granflow/pipeline/order_closure_fit.hpp"

namespace granflow::pipeline {
namespace {

// A profile of height H (φ = 0.58 below, 0 above: the free surface at H) with an empty q6 map and
// a shear stress whose continuum stress ratio μ_c rises from 0.3 at the base to 0.6 at the surface.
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
  p.mean["vx"] = p.mean["shear_rate"] = io::SectionMap::Ones(ny, nz);
  const io::SectionMap P = fitting::hydrostatic_pressure(p);
  io::SectionMap tau(ny, nz);
  for (int j = 0; j < ny; ++j) tau.row(j) = P.row(j) * (0.3 + 0.3 * p.y[j] / H);
  p.mean["stress_xy"] = tau;
  p.mean["stress_xz"] = io::SectionMap::Zero(ny, nz);
  for (const auto& [name, mean] : p.mean) p.std[name] = io::SectionMap::Zero(ny, nz);
  p.steady_state = io::SteadyState::reached;
  return p;
}

// Its q6 map set to the closure's (the residuals against a zero map are the model), plus noise.
void set_closure_map(io::Profiles& p, const fitting::OrderClosure& closure, double noise, std::mt19937& rng) {
  const Eigen::VectorXd model = order_map_residuals(p, "synthetic", closure).r;
  std::normal_distribution<double> normal(0.0, noise);
  io::SectionMap& q6 = p.mean["q6"];
  int b = 0;
  for (int j = 0; j < q6.rows() && b < model.size(); ++j)
    for (int k = 0; k < q6.cols(); ++k) q6(j, k) = model[b++] + (noise > 0 ? normal(rng) : 0.0);
}

fitting::OrderClosure closure_of(const std::vector<double>& theta) {
  fitting::OrderClosure c;
  if (theta.size() == 7) c.form = fitting::OrderClosureForm::stress_ratio;
  for (std::size_t i = 0; i < theta.size(); ++i) c.*fitting::kOrderClosureMembers[i] = theta[i];
  return c;
}

std::vector<double> parameters_of(const fitting::OrderClosure& c) {
  std::vector<double> theta;
  for (std::size_t i = 0; i < c.parameter_count(); ++i) theta.push_back(c.*fitting::kOrderClosureMembers[i]);
  return theta;
}

TEST(OrderClosureFit, JacobianMatchesCentralDifferences) {
  io::Profiles p = flat_profile(0.1);
  std::mt19937 rng(3);
  set_closure_map(p, closure_of({0.1, 0.9, 1.2, 8.0, 0.75, 0.45, 0.03}), 0.05, rng);
  for (const std::vector<double>& theta : {std::vector<double>{0.07, 0.85, 1.5, 15.0},
                                           std::vector<double>{0.07, 0.85, 1.5, 6.0, 0.7, 0.42, 0.05}}) {
    const OrderMapResiduals at = order_map_residuals(p, "synthetic", closure_of(theta));
    ASSERT_EQ(at.J.cols(), Eigen::Index(theta.size()));
    for (std::size_t i = 0; i < theta.size(); ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(theta[i]));
      std::vector<double> up = theta, down = theta;
      up[i] += h;
      down[i] -= h;
      const Eigen::VectorXd central = (order_map_residuals(p, "synthetic", closure_of(up)).r -
                                       order_map_residuals(p, "synthetic", closure_of(down)).r) /
                                      (2 * h);
      EXPECT_LT((at.J.col(Eigen::Index(i)) - central).cwiseAbs().maxCoeff(),
                1e-6 * std::max(1.0, central.cwiseAbs().maxCoeff()))
          << theta.size() << " parameters, parameter " << i;
    }
  }
}

// Scenes made by the closure itself, one more than its parameters (clustered errors need more
// scenes than free parameters), fitted back.
void expect_recovered(const std::vector<double>& truth, const std::vector<double>& tolerance_with_noise) {
  const fitting::OrderClosure closure = closure_of(truth);
  std::mt19937 rng(11);
  for (double noise : {0.0, 0.03}) {
    std::vector<io::Profiles> profiles;
    for (std::size_t s = 0; s <= truth.size(); ++s) {
      const double mu = 0.0001 + 0.15 * double(s) / double(truth.size());
      profiles.push_back(flat_profile(mu));
      set_closure_map(profiles.back(), closure, noise, rng);
    }
    std::vector<const io::Profiles*> pointers;
    std::vector<std::string> sources;
    for (const auto& p : profiles) pointers.push_back(&p), sources.push_back("synthetic_" + std::to_string(sources.size()) + ".h5");
    const OrderClosureFit fit = fit_order_closure(pointers, sources, closure.form);
    const std::vector<double> got = parameters_of(fit.closure);
    ASSERT_EQ(got.size(), truth.size());
    for (std::size_t i = 0; i < truth.size(); ++i) {
      // without noise: the truth to the solver's tolerance (relative 1e-5)
      const double tolerance = noise == 0.0 ? 1e-5 * std::max(1.0, std::abs(truth[i])) : tolerance_with_noise[i];
      EXPECT_NEAR(got[i], truth[i], tolerance) << "noise " << noise << ", parameter " << i;
    }
    EXPECT_NEAR(fit.summary.rms, noise, 0.1 * noise + 1e-7);
    EXPECT_EQ(fit.summary.scenes.size(), truth.size() + 1);
    for (std::size_t i = 0; i < fitting::kMaxOrderClosureParameters; ++i) {
      if (i >= truth.size()) {
        EXPECT_TRUE(std::isnan(fit.summary.standard_error[i])) << "parameter " << i;
      } else if (noise > 0) {
        EXPECT_GT(fit.summary.standard_error[i], 0.0) << "parameter " << i;
      }
    }
  }
}

TEST(OrderClosureFit, RecoversTheParametersOfItsOwnMaps) {
  // with σ = 0.03 on ~1500 bins the parameters move by ~σ/√n times the conditioning: 0.01 in q,
  // 5 % in ℓ0 and ℓ1
  expect_recovered({0.06, 0.93, 1.4, 22.0}, {0.01, 0.01, 0.07, 1.1});
}

TEST(OrderClosureFit, RecoversTheStressRatioFormOfItsOwnMaps) {
  // the same noise; μ* and w are set by the ~100 bins across the transition of each scene
  expect_recovered({0.06, 0.93, 1.4, 8.0, 0.8, 0.45, 0.02}, {0.01, 0.01, 0.07, 1.1, 0.01, 0.005, 0.005});
}

TEST(OrderClosureFit, NeedsTwoWallFrictions) {
  io::Profiles a = flat_profile(0.1), b = flat_profile(0.1);
  EXPECT_THROW(fit_order_closure({&a, &b}, {"a.h5", "b.h5"}, fitting::OrderClosureForm::wall_nucleation), Error);
}

}  // namespace
}  // namespace granflow::pipeline
