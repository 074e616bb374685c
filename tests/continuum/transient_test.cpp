// The start-up transient ρp φ ∂u/∂t = r(u) from rest (CVODE): the flow accelerates monotonically
// (at rest r = gravity > 0, and the operator is monotone, so ∂u/∂t stays ≥ 0) and settles on the
// steady state KINSOL finds for the same regularised problem.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum_scenes.hpp"
#include "granflow/continuum/continuation.hpp"
#include "granflow/continuum/cvode_transient_solver.hpp"
#include "granflow/continuum/kinsol_steady_solver.hpp"

namespace granflow::continuum {
namespace {

MomentumBalance channel(int ny, int nz, SideCondition walls) {
  fitting::Rheology r = testing::table_one();
  MomentumBalanceSpec s;
  s.grid = make_grid(ny, nz, 10.0, -5.0, 5.0, 0.0);
  s.west = s.east = walls;
  s.wall_friction = 0.2;
  const double beta = 28.0 * 3.14159265358979323846 / 180.0;
  s.g_sin = std::sin(beta);
  s.g_cos = std::cos(beta);
  s.rho_p = io::kParticleDensity;
  s.cell_laws.assign(ny * nz, LocalRheology::at(r, r.disordered.q6, 0.3));
  MomentumBalance problem(s);
  problem.set_phi(Eigen::VectorXd::Constant(ny * nz, 0.55));
  problem.set_regularisation(1e-3, 1e-3);
  return problem;
}

TEST(Transient, StartUpFromRestRisesMonotonicallyToTheSteadyState) {
  for (SideCondition walls : {SideCondition::frictionless, SideCondition::coulomb}) {
    MomentumBalance problem = channel(16, 6, walls);
    Eigen::VectorXd steady = Eigen::VectorXd::Constant(problem.size(), 1.0);
    SolverStats stats;
    ASSERT_TRUE(kinsol_steady_solve(problem, steady, SteadyTolerance{1e-10, 200}, stats));
    std::vector<double> times = {0.5, 2.0, 8.0, 32.0, 128.0, 512.0, 4096.0};
    auto states = cvode_transient(problem, Eigen::VectorXd::Zero(problem.size()), times, 1e-8, stats);
    double previous = 0.0;
    for (std::size_t i = 0; i < states.size(); ++i) {
      double q = solid_flow_rate(problem, states[i]);
      EXPECT_GT(q, previous) << "t = " << times[i];
      previous = q;
    }
    // after many relaxation times (H²ρφ/η ~ 10) the transient is gone: u → the KINSOL state,
    // to the integration tolerance times the condition of the problem
    EXPECT_LT((states.back() - steady).cwiseAbs().maxCoeff(), 1e-5 * steady.cwiseAbs().maxCoeff());
    // early on, before the shear reaches the surface, the top moves with the free-fall rate g sin β t
    EXPECT_LT(states[0].maxCoeff(), std::sin(28.0 * 3.14159265358979323846 / 180.0) * 0.5 * (1.0 + 1e-6));
  }
}

}  // namespace
}  // namespace granflow::continuum
