// MomentumBalance::jacobian() against central finite differences of MomentumBalance::residual(),
// entry by entry, for every side condition (Coulomb, no slip, frictionless, symmetry, on either
// side), the half-width grid with its symmetry plane, and the 1D reduction (one column).
//
// The field is chosen so that every switch of the discretisation is crossed on both sides:
//   - faces with |γ̇| below and above the yield regularisation ε (|γ̇|_ε = √(g_n² + g_t² + ε²)),
//   - Coulomb wall cells with |u| below and above the slip scale δ (s_δ(u) = u/√(u² + δ²)),
//   - faces with I below and above I_floor, where μ(I) continues linearly (local_rheology.hpp),
// with q6 varying over the section (so the face laws differ from the cell laws) and φ varying
// (so the pressure is not the uniform lithostatic one). φ is frozen inside a solve and the
// Jacobian is documented as the derivative at fixed φ (momentum_balance.hpp), so φ(I) does not
// enter it and is not differentiated here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "continuum_scenes.hpp"
#include "granflow/continuum/momentum_balance.hpp"

namespace granflow::continuum {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEpsilon = 1e-2;  // yield regularisation ε (1/time)
constexpr double kDelta = 1e-2;    // slip regularisation δ = ε d (velocity), as the continuation sets it
constexpr double kPhiFloor = 0.3;  // the scene default

// Finite-difference step and tolerance. For a residual component r(u) smooth on the scale L (in
// velocity units) the central difference (r(u + h e_c) − r(u − h e_c))/(2h) has truncation error
// (h²/6)|∂³r/∂u_c³| ≈ (h/L)² |∂r/∂u_c| and round-off ≈ ε_mach F/h, where F is the magnitude of the
// terms summed into r (face forces per volume, wall stress, weight). The shortest scale here is
// the regularisation: a face switches over Δg ≈ ε, i.e. Δu ≈ ε Δy ≥ 1e-2 · 0.5, and a wall cell
// over Δu ≈ δ = 1e-2, so L ≥ 5e-3. h = 1e-6 then gives truncation ≤ 4e-8 relative and round-off
// ≈ 2e-10 F, both far below the tolerance
//   |J_fd − J| ≤ kRelative · A + kRoundOff · ε_mach · F / h,
// with A the sum of the absolute values of the analytic contributions to the entry (the scale of
// the terms whose truncation errors add up, even where they cancel) and factors 25 and 100 above
// the estimates. Entries outside the analytic pattern have A = 0 and get the round-off bound only.
constexpr double kStep = 1e-6;
constexpr double kRelative = 1e-6;
constexpr double kRoundOff = 100.0;

// The analytic Jacobian as a dense matrix, with the per-entry scale A = Σ |contribution|.
struct Assembled {
  Eigen::MatrixXd J, scale;
  int out_of_band = 0;  // entries emitted beyond bandwidth() (the banded solver would lose them)
};

Assembled assemble(const MomentumBalance& mb, const Eigen::VectorXd& u) {
  const int n = mb.size();
  Assembled a{Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n)};
  mb.jacobian(u.data(), [&](int r, int c, double v) {
    a.J(r, c) += v;
    a.scale(r, c) += std::abs(v);
    if (std::abs(r - c) > mb.bandwidth()) ++a.out_of_band;
  });
  return a;
}

Eigen::MatrixXd central_differences(const MomentumBalance& mb, const Eigen::VectorXd& u, double h) {
  const int n = mb.size();
  Eigen::MatrixXd fd(n, n);
  Eigen::VectorXd up = u, rp(n), rm(n);
  for (int c = 0; c < n; ++c) {
    up[c] = u[c] + h;
    mb.residual(up.data(), rp.data());
    up[c] = u[c] - h;
    mb.residual(up.data(), rm.data());
    up[c] = u[c];
    fd.col(c) = (rp - rm) / (2.0 * h);
  }
  return fd;
}

// F_r: Σ |face force| / V_r + |wall stress| Δy / V_r + ρp φ g sin β, the size of what r_r sums.
Eigen::VectorXd term_magnitudes(const MomentumBalance& mb, const Eigen::VectorXd& u) {
  const auto& g = mb.grid();
  const auto& s = mb.spec();
  Eigen::VectorXd F(mb.size());
  for (int c = 0; c < mb.size(); ++c) F[c] = s.rho_p * mb.phi()[c] * s.g_sin;
  auto volume = [&](int c) { return g.dy(c / g.nz()) * g.dz(c % g.nz()); };
  for (std::size_t i = 0; i < mb.faces().size(); ++i) {
    const ViscousFace& f = mb.faces()[i];
    const double force = std::abs(mb.flux(i, u.data()).tau) * f.area;
    for (int c : {f.lower, f.upper})
      if (c >= 0) F[c] += force / volume(c);
  }
  for (int j = 0; j < g.ny(); ++j) {
    if (mb.is_coulomb(s.west)) F[g.index(j, 0)] += std::abs(mb.coulomb_stress(g.index(j, 0), u.data())) / g.dz(0);
    if (mb.is_coulomb(s.east)) {
      const int c = g.index(j, g.nz() - 1);
      F[c] += std::abs(mb.coulomb_stress(c, u.data())) / g.dz(g.nz() - 1);
    }
  }
  return F;
}

struct Comparison {
  int entries = 0;
  std::vector<std::pair<int, int>> failed;
  double worst = 0.0;        // max |J_fd − J| / tolerance
  double max_error = 0.0;    // max |J_fd − J|
  double max_relative = 0.0; // max |J_fd − J| / A over the pattern
  int nonzero_outside_band = 0;
};

Comparison compare(const MomentumBalance& mb, const Assembled& a, const Eigen::MatrixXd& fd, const Eigen::VectorXd& F,
                   double h) {
  Comparison out;
  const double eps = std::numeric_limits<double>::epsilon();
  for (int r = 0; r < fd.rows(); ++r) {
    for (int c = 0; c < fd.cols(); ++c) {
      const double error = std::abs(fd(r, c) - a.J(r, c));
      const double tolerance = kRelative * a.scale(r, c) + kRoundOff * eps * F[r] / h;
      ++out.entries;
      out.worst = std::max(out.worst, error / tolerance);
      out.max_error = std::max(out.max_error, error);
      if (a.scale(r, c) > 0.0) out.max_relative = std::max(out.max_relative, error / a.scale(r, c));
      if (error > tolerance) out.failed.emplace_back(r, c);
      if (std::abs(r - c) > mb.bandwidth() && std::abs(fd(r, c)) > tolerance) ++out.nonzero_outside_band;
    }
  }
  return out;
}

// The grids the solver builds (prediction.cpp): full width with both walls stretched, the half
// width [0, W/2] with its symmetry plane at z = 0 unstretched, and the single column of the 1D
// reduction.
enum class Layout { full_width, half_width, one_d };

struct Case {
  Layout layout;
  SideCondition west, east;
};

const char* side_name(SideCondition s) {
  switch (s) {
    case SideCondition::coulomb: return "coulomb";
    case SideCondition::no_slip: return "no_slip";
    case SideCondition::frictionless: return "frictionless";
    case SideCondition::symmetry: return "symmetry";
  }
  return "?";
}

std::string case_name(const Case& c) {
  const char* layout = c.layout == Layout::full_width ? "full" : c.layout == Layout::half_width ? "half" : "oned";
  return std::string(layout) + "_" + side_name(c.west) + "_" + side_name(c.east);
}

constexpr int kNy = 6, kNz = 5;
constexpr double kHeight = 6.0, kWidth = 5.0, kBeta = 28.0 * kPi / 180.0;

MomentumBalance make_problem(const Case& sides) {
  CrossSectionGrid grid;
  switch (sides.layout) {
    case Layout::full_width: grid = make_grid(kNy, kNz, kHeight, -0.5 * kWidth, 0.5 * kWidth, 0.3, true, true); break;
    case Layout::half_width: grid = make_grid(kNy, kNz, kHeight, 0.0, 0.5 * kWidth, 0.3, false, true); break;
    case Layout::one_d: grid = make_grid(kNy, 1, kHeight, -0.5 * kWidth, 0.5 * kWidth, 0.3, false, false); break;
  }
  const fitting::Rheology rheology = testing::table_one();
  MomentumBalanceSpec s;
  s.grid = grid;
  s.west = sides.west;
  s.east = sides.east;
  s.wall_friction = 0.3;
  s.g_sin = std::sin(kBeta);
  s.g_cos = std::cos(kBeta);
  s.rho_p = io::kParticleDensity;
  s.d = 1.0;
  // q6 from disordered (0.08) at the base to ordered (0.94) towards the top and one wall.
  for (int j = 0; j < grid.ny(); ++j)
    for (int k = 0; k < grid.nz(); ++k) {
      const double q6 = 0.08 + 0.8 * (j + 0.5 * k) / (grid.ny() + 0.5 * grid.nz());
      s.cell_laws.push_back(LocalRheology::at(rheology, q6, kPhiFloor));
    }
  MomentumBalance mb(std::move(s));
  Eigen::VectorXd phi(mb.size());
  for (int c = 0; c < mb.size(); ++c) phi[c] = 0.56 + 0.03 * std::sin(1.3 * c + 0.4);
  mb.set_phi(phi);
  mb.set_regularisation(kEpsilon, kDelta);
  return mb;
}

// A creeping bed (u ~ 1e-3, gradients ~ 1e-3 < ε, wall slip < δ) under a sheared layer whose
// top is sheared fast enough to pass I_floor; the z profile is not symmetric, and a small
// sinusoidal term in the cell index makes every gradient distinct.
Eigen::VectorXd velocity(const MomentumBalance& mb) {
  const auto& g = mb.grid();
  Eigen::VectorXd u(mb.size());
  const double y_bed = 2.0, z0 = g.z_faces[0], w = g.width();
  for (int j = 0; j < g.ny(); ++j)
    for (int k = 0; k < g.nz(); ++k) {
      const int c = g.index(j, k);
      const double eta = (g.z[k] - z0) / w;  // 0 … 1 across the solved width
      const double across = 0.35 + 0.65 * std::sin(kPi * (0.25 + 0.7 * eta));
      const double above = std::max(0.0, g.y[j] - y_bed) / (kHeight - y_bed);
      const double creep = 1e-3 * (1.0 + 0.4 * j + 0.25 * k + 0.1 * std::sin(2.1 * c));
      u[c] = 9.0 * across * above * above + creep;
    }
  return u;
}

// How often each side of each switch is visited (the test requires both sides of each).
struct Coverage {
  int below_epsilon = 0, above_epsilon = 0;  // faces, |γ̇| vs ε
  int below_floor = 0, above_floor = 0;      // faces, I vs I_floor
  int sticking = 0, sliding = 0;             // Coulomb wall cells, |u| vs δ
};

Coverage coverage(const MomentumBalance& mb, const Eigen::VectorXd& u) {
  Coverage cov;
  for (std::size_t i = 0; i < mb.faces().size(); ++i) {
    const FaceFlux q = mb.flux(i, u.data());
    (q.shear_rate < mb.epsilon() ? cov.below_epsilon : cov.above_epsilon)++;
    (q.I < mb.face_law(mb.faces()[i]).I_floor ? cov.below_floor : cov.above_floor)++;
  }
  const auto& g = mb.grid();
  for (int j = 0; j < g.ny(); ++j) {
    std::vector<int> walls;
    if (mb.is_coulomb(mb.spec().west)) walls.push_back(g.index(j, 0));
    if (mb.is_coulomb(mb.spec().east)) walls.push_back(g.index(j, g.nz() - 1));
    for (int c : walls) (std::abs(u[c]) < mb.slip_delta() ? cov.sticking : cov.sliding)++;
  }
  return cov;
}

std::vector<Case> all_cases() {
  const SideCondition sides[] = {SideCondition::coulomb, SideCondition::no_slip, SideCondition::frictionless,
                                 SideCondition::symmetry};
  std::vector<Case> cases;
  for (SideCondition w : sides)
    for (SideCondition e : sides) cases.push_back({Layout::full_width, w, e});
  for (SideCondition e : {SideCondition::coulomb, SideCondition::no_slip, SideCondition::frictionless})
    cases.push_back({Layout::half_width, SideCondition::symmetry, e});
  for (SideCondition s : {SideCondition::frictionless, SideCondition::coulomb})
    cases.push_back({Layout::one_d, s, s});
  return cases;
}

class JacobianVersusFiniteDifferences : public ::testing::TestWithParam<Case> {};

TEST_P(JacobianVersusFiniteDifferences, EveryEntryAgrees) {
  const MomentumBalance mb = make_problem(GetParam());
  const Eigen::VectorXd u = velocity(mb);

  const Coverage cov = coverage(mb, u);
  EXPECT_GT(cov.below_epsilon, 0);
  EXPECT_GT(cov.above_epsilon, 0);
  EXPECT_GT(cov.below_floor, 0);
  EXPECT_GT(cov.above_floor, 0);
  const bool coulomb = mb.is_coulomb(GetParam().west) || mb.is_coulomb(GetParam().east);
  if (coulomb) {
    EXPECT_GT(cov.sticking, 0);
    EXPECT_GT(cov.sliding, 0);
  }

  const Assembled a = assemble(mb, u);
  const Eigen::MatrixXd fd = central_differences(mb, u, kStep);
  const Comparison cmp = compare(mb, a, fd, term_magnitudes(mb, u), kStep);
  EXPECT_EQ(cmp.entries, mb.size() * mb.size());
  EXPECT_EQ(a.out_of_band, 0);
  EXPECT_EQ(cmp.nonzero_outside_band, 0);
  for (const auto& [r, c] : cmp.failed)
    ADD_FAILURE() << "J(" << r << ", " << c << ") = " << a.J(r, c) << ", finite differences " << fd(r, c);
  std::printf("[ jacobian ] %-30s %4d entries, max |error| %.2e, max error/A %.2e, max error/tolerance %.2e\n",
              case_name(GetParam()).c_str(), cmp.entries, cmp.max_error, cmp.max_relative, cmp.worst);
}

INSTANTIATE_TEST_SUITE_P(AllSides, JacobianVersusFiniteDifferences, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return case_name(p.param); });

// With a nonlocal excess fluidity (nonlocal_flow_rule.hpp) every face flux follows μ_Δ(I): a large
// excess in the creeping bed (below yield, μ = I/D), a deficit in a band above it (D < 0) and a
// small excess in the sheared layer, with the same side conditions and switches as above. Below
// yield the flux is τ = P g_n |γ̇| / (Δ |γ̇|_ε), which varies on the scale of |γ̇| itself (down to
// 1e-3 here, over cells of 0.5: L ≈ 5e-4 in velocity), so the step is 1e-7: truncation (h/L)² ≈
// 4e-8, and round-off ten times the bound above, still far below the terms' scale.
constexpr double kCreepStep = 1e-7;
TEST_P(JacobianVersusFiniteDifferences, EveryEntryAgreesWithAnExcessFluidity) {
  MomentumBalance mb = make_problem(GetParam());
  const Eigen::VectorXd u = velocity(mb);
  const auto& g = mb.grid();
  Eigen::VectorXd excess(mb.size());
  for (int j = 0; j < g.ny(); ++j)
    for (int k = 0; k < g.nz(); ++k)
      excess[g.index(j, k)] = g.y[j] < 2.0 ? 0.5 : g.y[j] < 3.0 ? -0.05 * (1.0 + 0.1 * k) : 0.02 * (1.0 + 0.3 * j);
  mb.set_excess_fluidity(excess);
  int creeping = 0, flowing = 0;
  for (std::size_t i = 0; i < mb.faces().size(); ++i)
    (mb.flux(i, u.data()).stress_ratio < mb.face_law(mb.faces()[i]).p.mu_s ? creeping : flowing)++;
  EXPECT_GT(creeping, 0);
  EXPECT_GT(flowing, 0);

  const Assembled a = assemble(mb, u);
  const Eigen::MatrixXd fd = central_differences(mb, u, kCreepStep);
  const Comparison cmp = compare(mb, a, fd, term_magnitudes(mb, u), kCreepStep);
  EXPECT_EQ(a.out_of_band, 0);
  EXPECT_EQ(cmp.nonzero_outside_band, 0);
  for (const auto& [r, c] : cmp.failed)
    ADD_FAILURE() << "J(" << r << ", " << c << ") = " << a.J(r, c) << ", finite differences " << fd(r, c);
}

// The comparison must see a wrong entry: one entry off by 1e-4 of its scale (a hundred times the
// tolerance), and one coupling left out, are each reported, and nothing else is.
Assembled with_entry(Assembled a, int r, int c, double value) {
  a.J(r, c) = value;
  return a;
}

TEST(JacobianComparison, DetectsAPerturbedEntryAndAMissingOne) {
  const MomentumBalance mb = make_problem({Layout::full_width, SideCondition::coulomb, SideCondition::no_slip});
  const Eigen::VectorXd u = velocity(mb);
  const Assembled a = assemble(mb, u);
  const Eigen::MatrixXd fd = central_differences(mb, u, kStep);
  const Eigen::VectorXd F = term_magnitudes(mb, u);
  ASSERT_TRUE(compare(mb, a, fd, F, kStep).failed.empty());

  // a diagonal entry of a sheared wall cell, and its off-diagonal coupling to the cell below
  const auto& g = mb.grid();
  const int r = g.index(g.ny() - 2, 0), below = g.index(g.ny() - 3, 0);
  ASSERT_GT(a.scale(r, r), 0.0);
  ASSERT_NE(a.J(r, below), 0.0);
  const Comparison scaled = compare(mb, with_entry(a, r, r, a.J(r, r) + 1e-4 * a.scale(r, r)), fd, F, kStep);
  ASSERT_EQ(scaled.failed.size(), 1u);
  EXPECT_EQ(scaled.failed[0], std::make_pair(r, r));
  const Comparison missing = compare(mb, with_entry(a, r, below, 0.0), fd, F, kStep);
  ASSERT_EQ(missing.failed.size(), 1u);
  EXPECT_EQ(missing.failed[0], std::make_pair(r, below));
}

}  // namespace
}  // namespace granflow::continuum
