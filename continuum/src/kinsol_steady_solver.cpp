#include "granflow/continuum/kinsol_steady_solver.hpp"

#include <kinsol/kinsol.h>

#include <cmath>
#include <cstdlib>
#include <string>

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

std::string flag_name(int flag) {
  char* name = KINGetReturnFlagName(flag);  // allocated by KINSOL
  std::string text = name ? name : "?";
  std::free(name);
  return text;
}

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

struct KinsolSteadySolver::Impl {
  const MomentumBalance& problem;
  detail::Context context;
  detail::Vector y, u_scale, f_scale;
  detail::JacobianSystem system;
  KinsolData data;
  KinsolMemory kin;

  explicit Impl(const MomentumBalance& p)
      : problem(p),
        y(p.size(), context.ctx),
        u_scale(p.size(), context.ctx),
        f_scale(p.size(), context.ctx),
        system(p, y.v, context.ctx),
        data{&p, &system},
        kin(context.ctx) {
    using detail::check_flag;
    const auto n = static_cast<double>(p.size());
    check_flag(KINSetErrHandlerFn(kin.mem, quiet, nullptr), "KINSetErrHandlerFn");
    check_flag(KINInit(kin.mem, residual_fn, y.v), "KINInit");
    check_flag(KINSetUserData(kin.mem, &data), "KINSetUserData");
    check_flag(KINSetLinearSolver(kin.mem, system.solver, system.A), "KINSetLinearSolver");
    check_flag(KINSetJacFn(kin.mem, jacobian_fn), "KINSetJacFn");
    check_flag(KINSetScaledStepTol(kin.mem, 1e-14), "KINSetScaledStepTol");
    check_flag(KINSetMaxSetupCalls(kin.mem, 1), "KINSetMaxSetupCalls");  // exact Newton: J every step
    check_flag(KINSetMaxNewtonStep(kin.mem, 1e3 * std::sqrt(n)), "KINSetMaxNewtonStep");
  }
};

KinsolSteadySolver::KinsolSteadySolver(const MomentumBalance& problem) : impl_(std::make_unique<Impl>(problem)) {}
KinsolSteadySolver::~KinsolSteadySolver() = default;
const MomentumBalance& KinsolSteadySolver::problem() const { return impl_->problem; }

bool KinsolSteadySolver::solve(Eigen::VectorXd& u, const SteadyTolerance& tolerance, SolverStats& stats) {
  using detail::check_flag;
  Impl& m = *impl_;
  const MomentumBalance& problem = m.problem;
  const sunindextype n = problem.size();
  for (sunindextype i = 0; i < n; ++i) m.y.data()[i] = u[i];
  const auto& s = problem.spec();
  double u_ref = std::max(u.cwiseAbs().maxCoeff(), 1e-8);
  for (sunindextype i = 0; i < n; ++i) {
    m.u_scale.data()[i] = 1.0 / u_ref;
    m.f_scale.data()[i] = 1.0 / (s.rho_p * problem.phi()[i] * s.g_sin);  // residual per local weight
  }
  check_flag(KINSetFuncNormTol(m.kin.mem, tolerance.tolerance), "KINSetFuncNormTol");
  check_flag(KINSetNumMaxIters(m.kin.mem, tolerance.max_iterations), "KINSetNumMaxIters");
  int flag = KINSol(m.kin.mem, m.y.v, KIN_LINESEARCH, m.u_scale.v, m.f_scale.v);
  long value = 0;  // KINSOL's counters restart with every KINSol call
  check_flag(KINGetNumNonlinSolvIters(m.kin.mem, &value), "KINGetNumNonlinSolvIters");
  stats.newton_iterations += value;
  check_flag(KINGetNumFuncEvals(m.kin.mem, &value), "KINGetNumFuncEvals");
  stats.residual_evaluations += value;
  check_flag(KINGetNumJacEvals(m.kin.mem, &value), "KINGetNumJacEvals");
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
      stats.last_failure = "KINSOL: " + flag_name(flag);
      return false;
    default:
      check_flag(flag, "KINSol");
  }
  Eigen::VectorXd solution = Eigen::Map<Eigen::VectorXd>(m.y.data(), n);
  if (!solution.allFinite()) {
    ++stats.kinsol_failures;
    stats.last_failure = "KINSOL: non-finite iterate";
    return false;
  }
  bool converged = scaled_residual_norm(problem, solution) <= tolerance.tolerance;
  if (!converged) {
    ++stats.kinsol_failures;
    stats.last_failure = "KINSOL: stopped above the residual tolerance";
  }
  u = solution;
  return converged;
}

bool kinsol_steady_solve(const MomentumBalance& problem, Eigen::VectorXd& u, const SteadyTolerance& tolerance,
                         SolverStats& stats) {
  KinsolSteadySolver solver(problem);
  return solver.solve(u, tolerance, stats);
}

}  // namespace granflow::continuum
