#include "granflow/continuum/nonlocal_newton.hpp"

#include <kinsol/kinsol.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "granflow/continuum/screened_poisson.hpp"
#include "sundials_support.hpp"

namespace granflow::continuum {
namespace {

// The coupled problem: its sizes, the scales, and the residual of one (u, Δ).
struct CoupledProblem {
  MomentumBalance& problem;
  NonlocalModel model;
  double g_scale = 1.0;  // Δ is solved as Δ/g_scale
  Eigen::VectorXd u, excess, momentum;
  Eigen::VectorXd Ad2;   // (A d)² per cell: the laws do not change during the solve

  int cells() const { return problem.size(); }

  // g per cell and μ per cell of the flow (u, Δ); sets the excess in the problem.
  Eigen::VectorXd fluidity(const double* x, Eigen::VectorXd& mu) {
    for (int c = 0; c < cells(); ++c) {
      u[c] = x[2 * c];
      excess[c] = g_scale * x[2 * c + 1];
    }
    problem.set_excess_fluidity(excess);
    mu = problem.cell_mean(u.data(), &FaceFlux::stress_ratio);
    const auto& s = problem.spec();
    return local_fluidity(mu, problem.pressure().at_cells, s.cell_laws, s.d, s.rho_p) + excess;
  }

  void residual(const double* x, double* f) {
    Eigen::VectorXd mu;
    const Eigen::VectorXd g = fluidity(x, mu);
    momentum.resize(cells());
    problem.residual(u.data(), momentum.data());
    const auto& s = problem.spec();
    const auto& grid = problem.grid();
    // Σ_f T_f (g_c − g_f), the field solver's two-point fluxes and boundary conditions
    Eigen::VectorXd flux = Eigen::VectorXd::Zero(cells());
    for_each_field_face(grid, fluidity_boundaries(model), [&](int c, int neighbour, double T, double value) {
      flux[c] += T * (g[c] - (neighbour >= 0 ? g[neighbour] : value));
    });
    for (int j = 0; j < grid.ny(); ++j) {
      for (int k = 0; k < grid.nz(); ++k) {
        const int c = grid.index(j, k);
        // r_c / (ρp φ_c g sin β): the momentum balance per local weight
        f[2 * c] = momentum[c] / (s.rho_p * problem.phi()[c] * s.g_sin);
        // (Σ_f T_f (g_c − g_f) + κ_c A_c Δ_c) per cell area, scaled
        const double kappa = std::abs(mu[c] - s.cell_laws[std::size_t(c)].p.mu_s) / Ad2[c];
        f[2 * c + 1] = (flux[c] / (grid.dy(j) * grid.dz(k)) + kappa * excess[c]) / (g_scale * (kappa + 1.0 / Ad2[c]));
      }
    }
  }
};

int residual_fn(N_Vector x, N_Vector f, void* data) {
  auto* p = static_cast<CoupledProblem*>(data);
  p->residual(N_VGetArrayPointer(x), N_VGetArrayPointer(f));
  for (sunindextype i = 0; i < N_VGetLength(f); ++i)
    if (!std::isfinite(N_VGetArrayPointer(f)[i])) return 1;  // recoverable: the line search backs off
  return 0;
}

void quiet(int, const char*, const char*, char*, void*) {}

std::string flag_name(int flag) {
  char* name = KINGetReturnFlagName(flag);
  std::string text = name ? name : "?";
  std::free(name);
  return text;
}

}  // namespace

NonlocalResult solve_nonlocal_newton(MomentumBalance& problem, Eigen::VectorXd& u, const NonlocalModel& model,
                                     const ContinuationOptions& options, SolverStats& stats) {
  using detail::check_flag;
  if (model.form != io::NonlocalForm::steady)
    throw Error("nonlocal fluidity: the Newton solver is for the steady form (nonlocal_form = \"steady\")",
                ErrorKind::bad_input);
  const int n = problem.size(), nz = problem.grid().nz();
  const auto& s = problem.spec();
  problem.set_excess_fluidity({});
  const Eigen::VectorXd mu0 = problem.cell_mean(u.data(), &FaceFlux::stress_ratio);
  const double g_start = local_fluidity(mu0, problem.pressure().at_cells, s.cell_laws, s.d, s.rho_p).maxCoeff();
  if (!(g_start > 0.0)) throw Error("nonlocal fluidity: no cell flows (g = 0 everywhere)", ErrorKind::no_solution);

  // The start: the local state (Δ = 0), whose momentum residual is already within the tolerance.
  NonlocalResult result;
  result.excess = Eigen::VectorXd::Zero(n);
  CoupledProblem coupled{problem, model, g_start, u, result.excess, {}, squared_cooperative_scale(s.cell_laws, model, s.d)};

  // KINSOL on the 2n interleaved unknowns, the band Jacobian by difference quotients.
  detail::Context context;
  const sunindextype size = 2 * n, band = 4 * nz + 3;
  detail::Vector x(size, context.ctx), x_scale(size, context.ctx), f_scale(size, context.ctx);
  const double u_ref = std::max(u.cwiseAbs().maxCoeff(), 1e-8);
  for (int c = 0; c < n; ++c) {
    x.data()[2 * c] = u[c];
    x.data()[2 * c + 1] = coupled.excess[c] / g_start;
    x_scale.data()[2 * c] = 1.0 / u_ref;
    x_scale.data()[2 * c + 1] = 1.0;
    f_scale.data()[2 * c] = f_scale.data()[2 * c + 1] = 1.0;
  }
  const std::unique_ptr<_generic_SUNMatrix, decltype(&SUNMatDestroy)> matrix(
      detail::check_pointer(SUNBandMatrix(size, band, band, context.ctx), "SUNBandMatrix"), &SUNMatDestroy);
  const std::unique_ptr<_generic_SUNLinearSolver, decltype(&SUNLinSolFree)> linear(
      detail::check_pointer(SUNLinSol_Band(x.v, matrix.get(), context.ctx), "SUNLinSol_Band"), &SUNLinSolFree);
  auto free_kinsol = [](void* mem) { KINFree(&mem); };
  const std::unique_ptr<void, decltype(free_kinsol)> memory(detail::check_pointer(KINCreate(context.ctx), "KINCreate"),
                                                            free_kinsol);
  void* kin = memory.get();
  check_flag(KINSetErrHandlerFn(kin, quiet, nullptr), "KINSetErrHandlerFn");
  check_flag(KINInit(kin, residual_fn, x.v), "KINInit");
  check_flag(KINSetUserData(kin, &coupled), "KINSetUserData");
  check_flag(KINSetLinearSolver(kin, linear.get(), matrix.get()), "KINSetLinearSolver");
  check_flag(KINSetFuncNormTol(kin, options.tolerance), "KINSetFuncNormTol");
  check_flag(KINSetScaledStepTol(kin, 1e-14), "KINSetScaledStepTol");
  check_flag(KINSetNumMaxIters(kin, 200), "KINSetNumMaxIters");
  check_flag(KINSetMaxSetupCalls(kin, 1), "KINSetMaxSetupCalls");
  const int flag = KINSol(kin, x.v, KIN_LINESEARCH, x_scale.v, f_scale.v);
  long value = 0;
  check_flag(KINGetNumNonlinSolvIters(kin, &value), "KINGetNumNonlinSolvIters");
  stats.newton_iterations += value;
  result.iterations = static_cast<int>(value);
  check_flag(KINGetNumFuncEvals(kin, &value), "KINGetNumFuncEvals");
  stats.residual_evaluations += value;
  check_flag(KINGetNumJacEvals(kin, &value), "KINGetNumJacEvals");
  stats.jacobian_evaluations += value;
  if (flag != KIN_SUCCESS && flag != KIN_INITIAL_GUESS_OK) {
    ++stats.kinsol_failures;
    stats.last_failure = "KINSOL: " + flag_name(flag);
    throw Error("nonlocal fluidity: Newton on the coupled flow and fluidity did not converge (" + flag_name(flag) +
                    "); nonlocal_solver = \"fixed_point\" is the robust one",
                ErrorKind::no_solution);
  }

  // The answer: u, Δ and g, and the fixed point's measure of it.
  Eigen::VectorXd mu;
  result.fluidity = coupled.fluidity(x.data(), mu);
  u = coupled.u;
  result.excess = coupled.excess;
  const Eigen::VectorXd g_field = fluidity_field(problem, mu, model, {});
  result.change = (g_field - result.fluidity).cwiseAbs().maxCoeff() / g_field.maxCoeff();
  return result;
}

}  // namespace granflow::continuum
