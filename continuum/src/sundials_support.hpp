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

#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "granflow/continuum/momentum_balance.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum::detail {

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

// The Jacobian matrix and its linear solver: banded (LU) when the bandwidth is small, KLU otherwise.
struct JacobianSystem {
  SUNMatrix A = nullptr;
  SUNLinearSolver solver = nullptr;
  bool banded = false;
  std::vector<Eigen::Triplet<double, sunindextype>> triplets;

  JacobianSystem(const MomentumBalance& problem, N_Vector y, SUNContext ctx) {
    const sunindextype n = problem.size();
    const sunindextype bw = problem.bandwidth();
    // banded LU measured faster than KLU up to 400 × 100 half-width sections (bench/continuum_bench)
    banded = bw <= 64;
    if (banded) {
      A = check_pointer(SUNBandMatrix(n, bw, bw, ctx), "SUNBandMatrix");
      solver = check_pointer(SUNLinSol_Band(y, A, ctx), "SUNLinSol_Band");
    } else {
      // the pattern: rows of the 9-point stencil (fixed, so KLU's symbolic factorisation is reused)
      Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
      sunindextype nnz = 0;
      problem.jacobian(zero.data(), [&](int, int, double) { ++nnz; });
      A = check_pointer(SUNSparseMatrix(n, n, nnz, CSC_MAT, ctx), "SUNSparseMatrix");
      solver = check_pointer(SUNLinSol_KLU(y, A, ctx), "SUNLinSol_KLU");
    }
  }
  ~JacobianSystem() {
    if (solver) SUNLinSolFree(solver);
    if (A) SUNMatDestroy(A);
  }
  JacobianSystem(const JacobianSystem&) = delete;
  JacobianSystem& operator=(const JacobianSystem&) = delete;

  // J = scale_c · ∂r/∂u row by row (scale = null: 1), plus shift on the diagonal.
  void fill(const MomentumBalance& problem, const double* u, SUNMatrix J, const double* row_scale = nullptr) {
    const sunindextype n = problem.size();
    if (SUNMatGetID(J) == SUNMATRIX_BAND) {
      check_flag(SUNMatZero(J), "SUNMatZero");
      problem.jacobian(u, [&](int r, int c, double v) { SM_ELEMENT_B(J, r, c) += row_scale ? row_scale[r] * v : v; });
      return;
    }
    triplets.clear();
    problem.jacobian(u, [&](int r, int c, double v) { triplets.emplace_back(r, c, row_scale ? row_scale[r] * v : v); });
    Eigen::SparseMatrix<double, Eigen::ColMajor, sunindextype> m(n, n);
    m.setFromTriplets(triplets.begin(), triplets.end());
    m.makeCompressed();
    if (m.nonZeros() > SM_NNZ_S(J)) throw Error("continuum: Jacobian pattern grew", ErrorKind::internal);
    sunindextype* colptr = SM_INDEXPTRS_S(J);
    sunindextype* rowval = SM_INDEXVALS_S(J);
    double* values = SM_DATA_S(J);
    for (sunindextype c = 0; c <= n; ++c) colptr[c] = m.outerIndexPtr()[c];
    for (sunindextype i = 0; i < m.nonZeros(); ++i) {
      rowval[i] = m.innerIndexPtr()[i];
      values[i] = m.valuePtr()[i];
    }
  }
};

}  // namespace granflow::continuum::detail
