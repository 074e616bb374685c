// The two engines agree statistically on a small, short scene over 16 shared settled beds (the
// longer, taller one is lammps_agreement_slow_test), and the same test rejects native runs with
// the sidewall friction doubled. See lammps_agreement.hpp for why shared beds and the statistic.
// Label slow: about 3.5 minutes alone (16 × both engines + the μpw-doubled native runs).
//
// Measured (16 beds, α = 1 %, ν = 15, k = 4.4 for the 10 rows): engines agree, largest t/k 0.44;
// the test detects |Δvx| above 0.03 in the base row, 0.06–0.09 above it, |Δφ| above 0.01–0.02.
// Power: native with μpw doubled (0.2 against LAMMPS's 0.1) from the same beds is rejected, t/k
// 1.40 in vx row 4 (0.44 against 0.69) and 1.29 in row 3. The old test (independent beds, 8
// seeds) passed it (t/k 0.64), and so does this one with 8 beds (0.71): a wrong law decorrelates
// the pair (sd(d) of vx row 4 0.16 against 0.08 for the right one), so the beds' sharing alone
// does not buy the power — the 16 beds (smaller k, √S) do. Not detectable at this size: kt/kn
// 0.5 instead of 2/7 (8 beds: largest t/k 0.34, Δvx ≤ 0.03).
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
