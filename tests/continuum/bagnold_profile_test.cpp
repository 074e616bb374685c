// No walls (frictionless), uniform q6: the Bagnold profile of docs/physics.md,
//   u(y) = (2/3)(Iβ/d)√(φ g cos β)[H^{3/2} − (H − y)^{3/2}],  Iβ = I0 (tan β − μs)/(μm − tan β),
// with φ = φ(Iβ) uniform (the stress ratio is tan β at every depth, so I is uniform too).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "continuum_scenes.hpp"

namespace granflow::continuum {
namespace {

struct ProfileError {
  double max_relative;  // max_j |u_j − u(y_j)| / u(H)
};

ProfileError bagnold_error(int ny, double beta_deg = 28.0, double H = 40.0) {
  fitting::Rheology r = testing::table_one();
  io::Scene scene = testing::channel_scene(H, beta_deg, "frictionless", 0.0, ny, 4, 1e-10);
  Prediction p = predict(scene, r, uniform_q6(r.disordered.q6));
  EXPECT_EQ(p.outcome, Outcome::flowing);
  EXPECT_EQ(p.reduction, Reduction::one_d);
  const double beta = beta_deg * std::numbers::pi / 180.0;
  const fitting::RheologyParameters& d = r.disordered;
  const double I_beta = fitting::inertial_number_for_friction(std::tan(beta), d);
  const double phi = fitting::volume_fraction(I_beta, d.phi_max, d.a, d.b);
  auto u = [&](double y) {
    return 2.0 / 3.0 * I_beta * std::sqrt(phi * std::cos(beta)) * (std::pow(H, 1.5) - std::pow(H - y, 1.5));
  };
  const auto& vx = p.field.map("vx");
  double err = 0.0;
  for (int j = 0; j < ny; ++j) {
    for (int k = 0; k < 4; ++k) err = std::max(err, std::abs(vx(j, k) - u(p.field.y[j])));
    EXPECT_NEAR(p.field.map("phi")(j, 0), phi, 1e-8) << j;  // uniform φ(Iβ)
  }
  return {err / u(H)};
}

TEST(BagnoldProfile, MatchesTheAnalyticProfileAtNy64) {
  // Required: relative max error below 1e-3 at ny = 64.
  EXPECT_LT(bagnold_error(64).max_relative, 1e-3);
}

TEST(BagnoldProfile, ConvergesAtLeastAtOrderOneAndAHalf) {
  // The faces carry the exact γ̇ = Iβ √(P/ρp)/d (1D: τ/P = tan β at every face), so the error is
  // the midpoint rule integrating γ̇ ∝ (H − y)^{1/2} from face to cell centre: O(h²) in the bulk,
  // O(h^{3/2}) in the top cell where the integrand has its square-root singularity.
  double e[4];
  int ny[4] = {16, 32, 64, 128};
  for (int i = 0; i < 4; ++i) e[i] = bagnold_error(ny[i]).max_relative;
  for (int i = 1; i < 4; ++i) {
    double order = std::log2(e[i - 1] / e[i]);
    std::printf("Bagnold ny = %d: max relative error %.3e, observed order %.3f\n", ny[i], e[i], order);
    EXPECT_GE(order, 1.5);
  }
}

}  // namespace
}  // namespace granflow::continuum
