#pragma once
#include <ceres/sized_cost_function.h>

#include "law_residuals.hpp"

namespace granflow::fitting {

// One bin of a law (law_residuals.hpp) as its own Ceres residual block: what a robust loss
// needs, as Ceres applies the loss to a block's squared norm. Parameter blocks: the law's θ,
// each of size 1 (bounded and shared one by one).
template <class Law>
class PointResidual final : public ceres::SizedCostFunction<1, 1, 1, 1> {
 public:
  explicit PointResidual(const WeightedPoint& point) : point_(point) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double theta[3] = {parameters[0][0], parameters[1][0], parameters[2][0]};
    double d[3];
    residuals[0] = Law::residual(point_, theta, d);
    if (jacobians)
      for (int k = 0; k < 3; ++k)
        if (jacobians[k]) jacobians[k][0] = d[k];
    return true;
  }

 private:
  const WeightedPoint point_;
};

}  // namespace granflow::fitting
