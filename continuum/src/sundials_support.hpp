#pragma once
// Internal: RAII for the SUNDIALS objects the two solvers share, every return value checked, and
// the Jacobian of the momentum balance written into a banded or a compressed-sparse-column matrix.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <string>
#include <vector>

#include "granflow/continuum/momentum_balance.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum::detail {

// Banded LU up to this half-bandwidth (nz + 1 of the solved grid), KLU beyond.
constexpr sunindextype kMaxBandwidth = 8;  // set from bench/continuum_bench

// A SUNDIALS flag < 0 is a failure: one line naming the call.
inline void check_flag(int flag, const char* call) {
  if (flag < 0) throw Error(std::string("continuum: SUNDIALS ") + call + " failed with flag " + std::to_string(flag),
                            ErrorKind::internal);
}
template <class T>
T* check_pointer(T* p, const char* call) {
  if (!p) throw Error(std::string("continuum: SUNDIALS ") + call + " returned no object", ErrorKind::internal);
  return p;
}

struct Context {
  SUNContext ctx = nullptr;
  Context() { check_flag(SUNContext_Create(nullptr, &ctx), "SUNContext_Create"); }
  ~Context() { SUNContext_Free(&ctx); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
};

struct Vector {
  N_Vector v = nullptr;
  Vector(sunindextype n, SUNContext ctx) : v(check_pointer(N_VNew_Serial(n, ctx), "N_VNew_Serial")) {}
  ~Vector() { N_VDestroy(v); }
  Vector(const Vector&) = delete;
  Vector& operator=(const Vector&) = delete;
  double* data() const { return N_VGetArrayPointer(v); }
};

// KLU that keeps its analysis across solver calls. KINSOL (and CVODE) initialise their linear
// solver at every KINSol/CVodeInit call, and SUNDIALS' KLU then orders (AMD) and factors from
// scratch with partial pivoting. The Jacobian's pattern never changes here, so only the first
// initialisation is passed on: later setups refactor with the kept ordering and pivots, and KLU
// factors afresh by itself when its reciprocal-condition estimate falls below ε^(2/3). A setup
// that fails with the kept pivots (a zero pivot; SUNDIALS' KLU then stays unusable) is retried
// once from a fresh analysis.
struct KeptAnalysisKlu {
  SUNLinearSolver klu;
  bool initialised = false;

  static KeptAnalysisKlu& of(SUNLinearSolver S) { return *static_cast<KeptAnalysisKlu*>(S->content); }
  static SUNLinearSolver create(N_Vector y, SUNMatrix A, SUNContext ctx) {
    SUNLinearSolver klu = check_pointer(SUNLinSol_KLU(y, A, ctx), "SUNLinSol_KLU");
    check_flag(SUNLinSol_KLUSetOrdering(klu, 0), "SUNLinSol_KLUSetOrdering");  // AMD: least fill on the grid
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    if (!S) SUNLinSolFree(klu);
    check_pointer(S, "SUNLinSolNewEmpty");
    S->content = new KeptAnalysisKlu{klu};
    S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
    S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
    S->ops->initialize = [](SUNLinearSolver self) {
      KeptAnalysisKlu& k = of(self);
      if (k.initialised) return int(SUNLS_SUCCESS);
      k.initialised = true;
      return SUNLinSolInitialize(k.klu);
    };
    S->ops->setup = [](SUNLinearSolver self, SUNMatrix J) {
      SUNLinearSolver inner = of(self).klu;
      const int flag = SUNLinSolSetup(inner, J);
      if (flag == SUNLS_SUCCESS || SUNLinSolInitialize(inner) != SUNLS_SUCCESS) return flag;
      return SUNLinSolSetup(inner, J);
    };
    S->ops->solve = [](SUNLinearSolver self, SUNMatrix J, N_Vector x, N_Vector b, realtype tol) {
      return SUNLinSolSolve(of(self).klu, J, x, b, tol);
    };
    S->ops->lastflag = [](SUNLinearSolver self) { return SUNLinSolLastFlag(of(self).klu); };
    S->ops->free = [](SUNLinearSolver self) {
      if (!self) return int(SUNLS_SUCCESS);
      SUNLinSolFree(of(self).klu);
      delete &of(self);
      self->content = nullptr;
      SUNLinSolFreeEmpty(self);
      return int(SUNLS_SUCCESS);
    };
    return S;
  }
};

// The Jacobian matrix and its linear solver: banded LU when the bandwidth is small, KLU otherwise.
// For KLU the compressed-sparse-column pattern is built once: jacobian() emits its entries in a
// fixed order, so entry i always lands in value slot[i] and a fill is a zero and one pass.
struct JacobianSystem {
  SUNMatrix A = nullptr;
  SUNLinearSolver solver = nullptr;
  bool banded = false;
  std::vector<sunindextype> slot, colptr, rowval;

  JacobianSystem(const MomentumBalance& problem, N_Vector y, SUNContext ctx) {
    const sunindextype n = problem.size();
    const sunindextype bw = problem.bandwidth();
    banded = bw <= kMaxBandwidth;
    if (banded) {
      A = check_pointer(SUNBandMatrix(n, bw, bw, ctx), "SUNBandMatrix");
      solver = check_pointer(SUNLinSol_Band(y, A, ctx), "SUNLinSol_Band");
      return;
    }
    std::vector<std::pair<sunindextype, sunindextype>> entries;  // (column, row) in emission order
    Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    problem.jacobian(zero.data(), [&](int r, int c, double) { entries.emplace_back(c, r); });
    std::vector<std::pair<sunindextype, sunindextype>> pattern = entries;
    std::sort(pattern.begin(), pattern.end());
    pattern.erase(std::unique(pattern.begin(), pattern.end()), pattern.end());
    const auto nnz = static_cast<sunindextype>(pattern.size());
    A = check_pointer(SUNSparseMatrix(n, n, nnz, CSC_MAT, ctx), "SUNSparseMatrix");
    colptr.assign(n + 1, 0);
    rowval.resize(nnz);
    for (sunindextype i = 0; i < nnz; ++i) {
      rowval[i] = pattern[i].second;
      ++colptr[pattern[i].first + 1];
    }
    for (sunindextype c = 0; c < n; ++c) colptr[c + 1] += colptr[c];
    slot.resize(entries.size());
    for (std::size_t i = 0; i < entries.size(); ++i)
      slot[i] = std::lower_bound(pattern.begin(), pattern.end(), entries[i]) - pattern.begin();
    solver = KeptAnalysisKlu::create(y, A, ctx);
  }
  ~JacobianSystem() {
    if (solver) SUNLinSolFree(solver);
    if (A) SUNMatDestroy(A);
  }
  JacobianSystem(const JacobianSystem&) = delete;
  JacobianSystem& operator=(const JacobianSystem&) = delete;

  // J = row_scale_r · ∂r/∂u (row_scale = null: 1). J is A or a matrix of the same pattern.
  void fill(const MomentumBalance& problem, const double* u, SUNMatrix J, const double* row_scale = nullptr) {
    if (SUNMatGetID(J) == SUNMATRIX_BAND) {
      check_flag(SUNMatZero(J), "SUNMatZero");
      problem.jacobian(u, [&](int r, int c, double v) { SM_ELEMENT_B(J, r, c) += row_scale ? row_scale[r] * v : v; });
      return;
    }
    // the solvers zero J (indices included, SUNMatZero_Sparse) before asking for it: restore the pattern
    if (SM_NNZ_S(J) != static_cast<sunindextype>(rowval.size()))
      throw Error("continuum: Jacobian matrix of another pattern", ErrorKind::internal);
    std::copy(colptr.begin(), colptr.end(), SM_INDEXPTRS_S(J));
    std::copy(rowval.begin(), rowval.end(), SM_INDEXVALS_S(J));
    double* values = SM_DATA_S(J);
    std::fill(values, values + SM_NNZ_S(J), 0.0);
    std::size_t i = 0;
    problem.jacobian(u, [&](int r, int, double v) { values[slot[i++]] += row_scale ? row_scale[r] * v : v; });
  }
};

}  // namespace granflow::continuum::detail
