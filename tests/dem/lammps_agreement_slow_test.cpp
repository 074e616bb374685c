// The two engines agree statistically on a taller scene (≈ 10 d, further from arrest) averaged
// longer, over 16 shared settled beds (label slow: 6 min), and the same test rejects native runs
// with the sidewall friction doubled. See lammps_agreement.hpp for why shared beds and the
// statistic. Measured (13 Dec 2026): largest t/k 0.84 for the engines (it detects |Δφ| > 0.007–0.02
// and |Δvx| > 0.006 at the base row to 0.13 at the top row); μpw doubled rejected at t/k up to
// 2.9. LAMMPS's vx is 7–9 % below the native one in every row from the fourth up — within the
// threshold, but of one sign (the rows of one bed are correlated): the dashpot's time level
// (dem/README.md) is the candidate.
#include "lammps_agreement.hpp"

namespace granflow::dem {
namespace {

TEST(LammpsAgreementSlow, PhiAndVxAgreeWithinTheSpreadOverSharedBeds) {
  GRANFLOW_SKIP_WITHOUT_LAMMPS();
  ::granflow::testing::expect_engines_agree(
      "[channel]\nlength = 6.0\nwidth = 6.0\n[particles]\ncount = 400\n"
      "[run]\nsettle_time = 10.0\nmax_steady_wait = 0.0\nsets = 4\nset_time = 2.5\nsample_interval = 0.25\n"
      "[measure]\nq6_cutoff = 1.4\nfields = [\"phi\", \"vx\"]\n",
      16, 0.01, {{"mu_pw doubled (0.2)", [](io::Scene& s) { s.channel.wall_friction *= 2.0; }}});
}

}  // namespace
}  // namespace granflow::dem
