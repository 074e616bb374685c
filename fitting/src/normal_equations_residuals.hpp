#pragma once
#include <ceres/sized_cost_function.h>

#include <array>
#include <cmath>

#include "law_residuals.hpp"

namespace granflow::fitting {

// All the bins of one law (law_residuals.hpp) as one Ceres residual block of four residuals
// that carries exactly what Levenberg–Marquardt uses of the n whitened residuals r and their
// Jacobian J (n × 3): the cost ½ rᵀr, the gradient g = Jᵀr and the Gauss–Newton matrix
// M = JᵀJ. One pass over the bins accumulates rᵀr, g and M; then, with a factor M = RᵀR,
//
//   ρ = (ρ₁, ρ₂),   Rᵀρ₁ = g,   ρ₂ = √(rᵀr − |ρ₁|²),   ∂ρ/∂θ as reported: [R; 0]
//
// gives |ρ|² = rᵀr, [R; 0]ᵀρ = g and [R; 0]ᵀ[R; 0] = M, so that the damped step
// (M + λD)δ = −g, the model decrease, Ceres' Jacobi scaling (the column norms, √M_kk) and its
// projected line search (the gradient) are those of the n-row problem, while Ceres stores and
// factors 4 rows instead of n. (|ρ₁|² = gᵀM⁻¹g ≤ rᵀr: the part of the cost a Gauss–Newton step
// removes.) The reported ∂ρ/∂θ is not the derivative of ρ(θ) (only ½|ρ|² is a function Ceres
// differentiates); hence this block is for least squares without a robust loss, which would act
// on |ρ|² as a whole, and is not for Ceres' gradient checker.
//
// R is computed on the equilibrated matrix: with S = diag(M_kk^−½), S M S = Pᵀ L D Lᵀ P (pivoted
// LDLᵀ, unit diagonal), R = D^½ Lᵀ P S⁻¹ and ρ₁ = D^−½ L⁻¹ P S g; a pivot D_k ≤ 10⁻¹⁴ (the data
// do not determine that combination of θ) contributes a zero row of R and ρ₁,k = 0.
//
// Ceres evaluates each accepted point up to three times (the candidate's cost, the gradient of its
// projected line search, the Jacobian of the accepted step); the block keeps the ρ and R of the
// last θ and answers a repeated θ from them. That memo makes Evaluate unsafe to call from two
// threads at once: the fit solves with one thread.
template <class Law>
class NormalEquationsResiduals final : public ceres::SizedCostFunction<4, 1, 1, 1> {
 public:
  NormalEquationsResiduals(const WeightedPoint* points, int count) : points_(points), count_(count) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  // ρ and R = ∂ρ/∂θ (its first three rows; the fourth is zero) at θ.
  void compute(const std::array<double, 3>& theta) const;

  const WeightedPoint* points_;
  int count_;
  mutable std::array<double, 3> theta_{std::nan(""), std::nan(""), std::nan("")};
  mutable std::array<double, 4> rho_{};
  mutable std::array<std::array<double, 3>, 3> R_{};
};

}  // namespace granflow::fitting
