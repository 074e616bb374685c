// What the solver skips must not change the answer: frictionless walls in 2D give the 1D
// solution, half the width gives the full width, and KINSOL and CVODE reach the same steady state.
#include <gtest/gtest.h>

#include "continuum_scenes.hpp"

namespace granflow::continuum {
namespace {

double max_relative_difference(const io::SectionMap& a, const io::SectionMap& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

TEST(Reductions, FrictionlessWallsIn2DGiveThe1DSolution) {
  // z-independent data and zero wall flux: the 2D discrete system has the 1D solution exactly
  // (every z-gradient vanishes), so the two agree to the solver tolerance (1e-10 scaled residual).
  fitting::Rheology r = testing::table_one();
  io::Scene scene = testing::channel_scene(20.0, 26.0, "frictionless", 0.0, 32, 6, 1e-10);
  Prediction one = predict(scene, r, uniform_q6(0.5));
  PredictionOptions full;
  full.reduce = false;
  Prediction two = predict(scene, r, uniform_q6(0.5), full);
  EXPECT_EQ(one.reduction, Reduction::one_d);
  EXPECT_EQ(two.reduction, Reduction::full_width);
  EXPECT_LT(max_relative_difference(two.field.map("vx"), one.field.map("vx")), 1e-8);
  EXPECT_LT(max_relative_difference(two.field.map("phi"), one.field.map("phi")), 1e-8);
}

TEST(Reductions, HalfWidthEqualsFullWidth) {
  // Mirror symmetry: the full solution is symmetric, so its right half solves the half problem
  // with a zero-flux plane at z = 0; both converge to 1e-10, and agree to that over the conditioning.
  fitting::Rheology r = testing::table_one();
  io::Scene scene = testing::channel_scene(20.0, 28.0, "coulomb", 0.1, 24, 8, 1e-10);
  scene.continuum.stretching = 0.3;
  Prediction half = predict(scene, r, uniform_q6(r.disordered.q6));
  PredictionOptions full;
  full.reduce = false;
  Prediction whole = predict(scene, r, uniform_q6(r.disordered.q6), full);
  EXPECT_EQ(half.reduction, Reduction::half_width);
  EXPECT_LT(max_relative_difference(half.field.map("vx"), whole.field.map("vx")), 1e-7);
  EXPECT_NEAR(half.flow_rate, whole.flow_rate, 1e-7 * whole.flow_rate);
  EXPECT_NEAR(half.fixed_bed_height, whole.fixed_bed_height, 1e-12);
}

TEST(Reductions, KinsolAndCvodeReachTheSameSteadyState) {
  // The same regularised problem (ε = 1e-6 fixed) by Newton and by time integration to rest:
  // both stop at a scaled residual of 1e-8; the solutions then agree to about that times the
  // condition of the regularised problem; 1e-5 relative is what the fixed-bed scene allows.
  fitting::Rheology r = testing::table_one();
  for (const char* walls : {"coulomb", "no_slip"}) {
    io::Scene scene = testing::channel_scene(15.0, 28.0, walls, 0.2, 20, 8, 1e-8);
    scene.continuum.regularisation = 1e-6;
    scene.continuum.method = io::SolverMethod::kinsol;
    Prediction newton = predict(scene, r, uniform_q6(r.disordered.q6));
    scene.continuum.method = io::SolverMethod::cvode;
    Prediction transient = predict(scene, r, uniform_q6(r.disordered.q6));
    EXPECT_EQ(newton.stats.method, "kinsol");
    EXPECT_EQ(transient.stats.method, "cvode");
    EXPECT_GT(transient.stats.time_steps, 0);
    EXPECT_LT(max_relative_difference(transient.field.map("vx"), newton.field.map("vx")), 1e-5) << walls;
    EXPECT_NEAR(transient.flow_rate, newton.flow_rate, 1e-5 * newton.flow_rate) << walls;
  }
}

}  // namespace
}  // namespace granflow::continuum
