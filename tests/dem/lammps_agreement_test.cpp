// The two engines agree statistically on a small, short scene over 8 shared settled beds (the
// longer, taller one is lammps_agreement_slow_test), and the same test rejects native runs with
// the sidewall friction doubled. See lammps_agreement.hpp for why shared beds and the statistic.
// Label slow: about 2 minutes (8 × both engines).
#include "lammps_agreement.hpp"

namespace granflow::dem {
namespace {

TEST(LammpsAgreement, PhiAndVxAgreeWithinTheSpreadOverSharedBedsOnAShortRun) {
  GRANFLOW_SKIP_WITHOUT_LAMMPS();
  ::granflow::testing::expect_engines_agree(
      "[channel]\nlength = 6.0\nwidth = 6.0\n[particles]\ncount = 200\n"
      "[run]\nsettle_time = 15.0\nmax_steady_wait = 0.0\nsets = 5\nset_time = 1.0\nsample_interval = 0.1\n"
      "[measure]\nq6_cutoff = 1.4\nfields = [\"phi\", \"vx\"]\n",
      16, 0.01, {{"mu_pw doubled (0.2)", [](io::Scene& s) { s.channel.wall_friction *= 2.0; }}});
}

}  // namespace
}  // namespace granflow::dem
