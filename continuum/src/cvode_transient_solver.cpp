#include "granflow/continuum/cvode_transient_solver.hpp"

#include <cvode/cvode.h>

#include <cmath>
#include <cstdlib>

#include "granflow/continuum/kinsol_steady_solver.hpp"
#include "sundials_support.hpp"

namespace granflow::continuum {
namespace {

struct CvodeData {
  const MomentumBalance* problem;
  detail::JacobianSystem* system;
  Eigen::VectorXd inverse_inertia;  // 1/(ρp φ_c)
};

// ∂u/∂t = r(u)/(ρp φ)
int rhs_fn(sunrealtype, N_Vector u, N_Vector dudt, void* data) {
  auto* d = static_cast<CvodeData*>(data);
  double* out = N_VGetArrayPointer(dudt);
  d->problem->residual(N_VGetArrayPointer(u), out);
  for (sunindextype i = 0; i < N_VGetLength(dudt); ++i) {
    out[i] *= d->inverse_inertia[i];
    if (!std::isfinite(out[i])) return 1;  // recoverable: CVODE retries with a smaller step
  }
  return 0;
}

int jacobian_fn(sunrealtype, N_Vector u, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<CvodeData*>(data);
  d->system->fill(*d->problem, N_VGetArrayPointer(u), J, d->inverse_inertia.data());
  return 0;
}

void quiet(int, const char*, const char*, char*, void*) {}  // library code never prints

// One CVODE integration from u0 at t = 0; step() advances to an output time.
class Integrator {
 public:
  Integrator(const MomentumBalance& problem, const Eigen::VectorXd& u0, double rtol, double atol)
      : y_(problem.size(), context_.ctx), system_(problem, y_.v, context_.ctx) {
    using detail::check_flag;
    const auto& s = problem.spec();
    data_.problem = &problem;
    data_.system = &system_;
    data_.inverse_inertia = (s.rho_p * problem.phi()).cwiseInverse();
    for (int i = 0; i < problem.size(); ++i) y_.data()[i] = u0[i];
    mem_ = detail::check_pointer(CVodeCreate(CV_BDF, context_.ctx), "CVodeCreate");
    check_flag(CVodeSetErrHandlerFn(mem_, quiet, nullptr), "CVodeSetErrHandlerFn");
    check_flag(CVodeInit(mem_, rhs_fn, 0.0, y_.v), "CVodeInit");
    check_flag(CVodeSetUserData(mem_, &data_), "CVodeSetUserData");
    check_flag(CVodeSStolerances(mem_, rtol, atol), "CVodeSStolerances");
    check_flag(CVodeSetLinearSolver(mem_, system_.solver, system_.A), "CVodeSetLinearSolver");
    check_flag(CVodeSetJacFn(mem_, jacobian_fn), "CVodeSetJacFn");
    check_flag(CVodeSetMaxNumSteps(mem_, 20000), "CVodeSetMaxNumSteps");  // per output interval
    // The regularised yield makes the Jacobian change by orders of magnitude between steps:
    // a fresh one at every step keeps the BDF's Newton iteration converging.
    check_flag(CVodeSetLSetupFrequency(mem_, 1), "CVodeSetLSetupFrequency");
    check_flag(CVodeSetJacEvalFrequency(mem_, 1), "CVodeSetJacEvalFrequency");
  }
  ~Integrator() { CVodeFree(&mem_); }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // Advances to t_out; false if CVODE could not (convergence or error-test failures).
  bool step(double t_out) {
    double t = 0.0;
    int flag = CVode(mem_, t_out, y_.v, &t, CV_NORMAL);
    last_flag_ = flag;
    last_time_ = t;
    if (flag == CV_CONV_FAILURE || flag == CV_ERR_FAILURE || flag == CV_TOO_MUCH_WORK || flag == CV_RHSFUNC_FAIL ||
        flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR || flag == CV_LSETUP_FAIL ||
        flag == CV_LSOLVE_FAIL || flag == CV_TOO_CLOSE)
      return false;
    detail::check_flag(flag, "CVode");
    return true;
  }
  std::string failure() const {
    char* name = CVodeGetReturnFlagName(last_flag_);  // allocated by CVODE
    std::string text = std::string("CVODE stopped at t = ") + std::to_string(last_time_) + ": " + (name ? name : "?");
    std::free(name);
    return text;
  }
  Eigen::VectorXd state() const { return Eigen::Map<const Eigen::VectorXd>(y_.data(), data_.inverse_inertia.size()); }

  void add_stats(SolverStats& stats) const {
    using detail::check_flag;
    long value = 0;
    check_flag(CVodeGetNumSteps(mem_, &value), "CVodeGetNumSteps");
    stats.time_steps += value;
    check_flag(CVodeGetNumRhsEvals(mem_, &value), "CVodeGetNumRhsEvals");
    stats.residual_evaluations += value;
    check_flag(CVodeGetNumJacEvals(mem_, &value), "CVodeGetNumJacEvals");
    stats.jacobian_evaluations += value;
    check_flag(CVodeGetNumLinSolvSetups(mem_, &value), "CVodeGetNumLinSolvSetups");
    stats.linear_setups += value;
  }

 private:
  detail::Context context_;
  detail::Vector y_;
  detail::JacobianSystem system_;
  CvodeData data_;
  void* mem_ = nullptr;
  int last_flag_ = 0;
  double last_time_ = 0.0;
};

// An absolute velocity tolerance: the free-fall velocity over the depth, √(g sin β H), times rtol.
double velocity_scale(const MomentumBalance& problem, const Eigen::VectorXd& u) {
  const auto& s = problem.spec();
  return std::max(u.cwiseAbs().maxCoeff(), std::sqrt(s.g_sin * problem.grid().height));
}

}  // namespace

std::vector<Eigen::VectorXd> cvode_transient(const MomentumBalance& problem, const Eigen::VectorXd& u0,
                                             const std::vector<double>& times, double relative_tolerance,
                                             SolverStats& stats) {
  Integrator integrator(problem, u0, relative_tolerance, relative_tolerance * velocity_scale(problem, u0));
  std::vector<Eigen::VectorXd> out;
  double previous = 0.0;
  for (double t : times) {
    if (!(t > previous) && !out.empty())
      throw Error("continuum: transient output times must increase", ErrorKind::bad_input);
    if (!integrator.step(t)) {
      integrator.add_stats(stats);
      throw Error("continuum: CVODE could not integrate the transient past t = " + std::to_string(previous),
                  ErrorKind::no_solution);
    }
    out.push_back(integrator.state());
    previous = t;
  }
  integrator.add_stats(stats);
  return out;
}

bool cvode_steady_solve(const MomentumBalance& problem, Eigen::VectorXd& u, const SteadyTolerance& tolerance,
                        SolverStats& stats, double t_max) {
  // The steady residual is reached as the transient decays; integrate with a local error well
  // below the target so that the BDF's Newton solves do not leave a residual floor above it.
  const double rtol = std::max(1e-2 * tolerance.tolerance, 1e-12);
  Integrator integrator(problem, u, rtol, rtol * velocity_scale(problem, u));
  const auto& s = problem.spec();
  double t_out = std::sqrt(problem.grid().height / std::max(s.g_sin, 1e-12));  // √(H/g sin β)
  bool converged = false;
  Eigen::VectorXd state = u;
  // Steady when the residual meets the tolerance, or when the velocity changed by less than the
  // tolerance (relative to its maximum) over the last doubling of the time: at small ε the fixed
  // bed's viscosity μP/ε turns the integrator's velocity error into residuals far above any
  // force tolerance, so the time integration is judged on the velocity it integrates.
  while (t_out <= t_max) {
    if (!integrator.step(t_out)) {
      stats.last_failure = integrator.failure();
      break;
    }
    Eigen::VectorXd next = integrator.state();
    double change = (next - state).cwiseAbs().maxCoeff() / std::max(next.cwiseAbs().maxCoeff(), 1e-300);
    state = next;
    if (change <= tolerance.tolerance || scaled_residual_norm(problem, state) <= tolerance.tolerance) {
      converged = true;
      break;
    }
    t_out *= 2.0;
  }
  if (!converged && stats.last_failure.empty()) stats.last_failure = "CVODE did not settle by t = " + std::to_string(t_max);
  integrator.add_stats(stats);
  if (state.allFinite()) u = state;
  return converged;
}

}  // namespace granflow::continuum
