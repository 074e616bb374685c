#include "granflow/continuum/kinsol_steady_solver.hpp"

#include <kinsol/kinsol.h>

#include <cmath>

#include "sundials_support.hpp"

namespace granflow::continuum {
namespace {

struct KinsolData {
  const MomentumBalance* problem;
  detail::JacobianSystem* system;
};

int residual_fn(N_Vector u, N_Vector r, void* data) {
  auto* d = static_cast<KinsolData*>(data);
  d->problem->residual(N_VGetArrayPointer(u), N_VGetArrayPointer(r));
  for (sunindextype i = 0; i < N_VGetLength(r); ++i)
    if (!std::isfinite(N_VGetArrayPointer(r)[i])) return 1;  // recoverable: the line search backs off
  return 0;
}

int jacobian_fn(N_Vector u, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector) {
  auto* d = static_cast<KinsolData*>(data);
  d->system->fill(*d->problem, N_VGetArrayPointer(u), J);
  return 0;
}

void quiet(int, const char*, const char*, char*, void*) {}  // library code never prints

struct KinsolMemory {
  void* mem = nullptr;
  explicit KinsolMemory(SUNContext ctx) : mem(detail::check_pointer(KINCreate(ctx), "KINCreate")) {}
  ~KinsolMemory() { KINFree(&mem); }
  KinsolMemory(const KinsolMemory&) = delete;
  KinsolMemory& operator=(const KinsolMemory&) = delete;
};

}  // namespace

double scaled_residual_norm(const MomentumBalance& problem, const Eigen::VectorXd& u) {
  Eigen::VectorXd r(problem.size());
  problem.residual(u.data(), r.data());
  const auto& s = problem.spec();
  double norm = 0.0;
  for (int c = 0; c < problem.size(); ++c) {
    double v = std::abs(r[c]) / (s.rho_p * problem.phi()[c] * s.g_sin);
    if (!std::isfinite(v)) return HUGE_VAL;
    norm = std::max(norm, v);
  }
  return norm;
}

bool kinsol_steady_solve(const MomentumBalance& problem, Eigen::VectorXd& u, const SteadyTolerance& tolerance,
                         SolverStats& stats) {
  using detail::check_flag;
  const sunindextype n = problem.size();
  detail::Context context;
  detail::Vector y(n, context.ctx), u_scale(n, context.ctx), f_scale(n, context.ctx);
  for (sunindextype i = 0; i < n; ++i) y.data()[i] = u[i];
  const auto& s = problem.spec();
  double u_ref = std::max(u.cwiseAbs().maxCoeff(), 1e-8);
  for (sunindextype i = 0; i < n; ++i) {
    u_scale.data()[i] = 1.0 / u_ref;
    f_scale.data()[i] = 1.0 / (s.rho_p * problem.phi()[i] * s.g_sin);  // residual per local weight
  }
  detail::JacobianSystem system(problem, y.v, context.ctx);
  KinsolData data{&problem, &system};
  KinsolMemory kin(context.ctx);
  check_flag(KINSetErrHandlerFn(kin.mem, quiet, nullptr), "KINSetErrHandlerFn");
  check_flag(KINInit(kin.mem, residual_fn, y.v), "KINInit");
  check_flag(KINSetUserData(kin.mem, &data), "KINSetUserData");
  check_flag(KINSetLinearSolver(kin.mem, system.solver, system.A), "KINSetLinearSolver");
  check_flag(KINSetJacFn(kin.mem, jacobian_fn), "KINSetJacFn");
  check_flag(KINSetFuncNormTol(kin.mem, tolerance.tolerance), "KINSetFuncNormTol");
  check_flag(KINSetScaledStepTol(kin.mem, 1e-14), "KINSetScaledStepTol");
  check_flag(KINSetNumMaxIters(kin.mem, tolerance.max_iterations), "KINSetNumMaxIters");
  check_flag(KINSetMaxSetupCalls(kin.mem, 1), "KINSetMaxSetupCalls");  // exact Newton: J every step
  check_flag(KINSetMaxNewtonStep(kin.mem, 1e3 * std::sqrt(static_cast<double>(n))), "KINSetMaxNewtonStep");
  int flag = KINSol(kin.mem, y.v, KIN_LINESEARCH, u_scale.v, f_scale.v);
  long value = 0;
  check_flag(KINGetNumNonlinSolvIters(kin.mem, &value), "KINGetNumNonlinSolvIters");
  stats.newton_iterations += value;
  check_flag(KINGetNumFuncEvals(kin.mem, &value), "KINGetNumFuncEvals");
  stats.residual_evaluations += value;
  check_flag(KINGetNumJacEvals(kin.mem, &value), "KINGetNumJacEvals");
  stats.jacobian_evaluations += value;
  switch (flag) {
    case KIN_SUCCESS:
    case KIN_INITIAL_GUESS_OK:
    case KIN_STEP_LT_STPTOL:
      break;
    case KIN_LINESEARCH_NONCONV:
    case KIN_MAXITER_REACHED:
    case KIN_MXNEWT_5X_EXCEEDED:
    case KIN_LINESEARCH_BCFAIL:
    case KIN_LINSOLV_NO_RECOVERY:
    case KIN_LSETUP_FAIL:
    case KIN_LSOLVE_FAIL:
    case KIN_SYSFUNC_FAIL:
    case KIN_FIRST_SYSFUNC_ERR:
    case KIN_REPTD_SYSFUNC_ERR:
      ++stats.kinsol_failures;
      return false;
    default:
      check_flag(flag, "KINSol");
  }
  Eigen::VectorXd solution = Eigen::Map<Eigen::VectorXd>(y.data(), n);
  if (!solution.allFinite()) {
    ++stats.kinsol_failures;
    return false;
  }
  bool converged = scaled_residual_norm(problem, solution) <= tolerance.tolerance;
  if (!converged) ++stats.kinsol_failures;
  u = solution;
  return converged;
}

}  // namespace granflow::continuum
