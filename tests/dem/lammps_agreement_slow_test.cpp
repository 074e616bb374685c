// The two engines agree statistically on a taller scene averaged longer (label slow: about a
// minute per engine). See lammps_agreement.hpp for the statistic.
#include "lammps_agreement.hpp"

namespace granflow::dem {
namespace {

TEST(LammpsAgreementSlow, PhiAndVxAgreeWithinTheSpreadOverSets) {
  GRANFLOW_SKIP_WITHOUT_LAMMPS();
  ::granflow::testing::expect_engines_agree(
      "[channel]\nlength = 6.0\nwidth = 6.0\n[particles]\ncount = 400\n"
      "[run]\nsettle_time = 10.0\nmax_steady_wait = 0.0\nsets = 8\nset_time = 5.0\nsample_interval = 0.25\n"
      "[measure]\nq6_cutoff = 1.4\nfields = [\"phi\", \"vx\"]\n",
      0.01);
}

}  // namespace
}  // namespace granflow::dem
