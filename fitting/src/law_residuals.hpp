#pragma once
#include <cmath>

#include "weighted_point.hpp"

namespace granflow::fitting {

// The whitened residual of one bin under μ(I), with its gradient in the law's parameters
// θ = (μs, Δ, I0), μm = μs + Δ (rheology.hpp):
//
//   r = (μ − μs − Δ w) / s,   w = I / (I + I0)
//
//   ∂r/∂μs = −1 / s
//   ∂r/∂Δ  = −w / s
//   ∂r/∂I0 = Δ I / ((I + I0)² s) = Δ w / ((I + I0) s)
struct FrictionLaw {
  // r at θ; the gradient into d[3] unless d is null.
  static double residual(const WeightedPoint& p, const double* theta, double* d) {
    const double delta = theta[1], inverse = 1.0 / (p.I + theta[2]), w = p.I * inverse;
    if (d) d[0] = -p.weight, d[1] = -w * p.weight, d[2] = delta * w * inverse * p.weight;
    return (p.value - theta[0] - delta * w) * p.weight;
  }
};

// The whitened residual of one bin under φ(I), with its gradient in θ = (φmax, a, b):
//
//   r = (φ − φmax + a x) / s,   x = I^b = exp(b ln I)
//
//   ∂r/∂φmax = −1 / s
//   ∂r/∂a    = x / s
//   ∂r/∂b    = a x ln I / s
struct VolumeFractionLaw {
  static double residual(const WeightedPoint& p, const double* theta, double* d) {
    const double a = theta[1], x = std::exp(theta[2] * p.log_I);
    if (d) d[0] = -p.weight, d[1] = x * p.weight, d[2] = a * x * p.log_I * p.weight;
    return (p.value - theta[0] + a * x) * p.weight;
  }
};

}  // namespace granflow::fitting
