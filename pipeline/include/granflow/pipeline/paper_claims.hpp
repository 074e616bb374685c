#pragma once
// The reference paper's claims (Mandal & Khakhar: Figs. 2–6 and Table I), one by one, each with
// granflow's number on the shipped DEM data and a verdict, for the README's table (`make demo`).
//
// The series is the steady shipped profiles at the paper's flowing height and inclination
// (N = 4500 in Lx = Lz = 10, the paper's N = 9000 in Lx = 20 at the same particles per wall area;
// β = 28°), ordered by μpw; the centre line is the column nearest z = 0 (or the two straddling it).
// On it, with H the material top (the top of the highest bin with φ ≥ 0.3) and the flowing layer
// from the DEM's fixed-bed top h_b (continuum::dem_fixed_bed) + 1 d to H − 1 d:
//   Bagnold deviation   ‖vx − v_B‖/‖vx‖ over the material bins below H − 1, v_B = v0 + c (H^{3/2} − (H − y)^{3/2})
//                       fitted by linear least squares (a slip velocity v0 and the Bagnold amplitude c);
//   compaction          H(μpw = 1e-4) − H(μpw = 0.15);
//   φ depth trend       mean φ over the lower half of the flowing layer minus the upper half;
//   layering            the coefficient of variation std(n)/mean(n) of the fine number density
//                       n(y) (0.05 d bins) over the flowing layer;
//   mid-layer order     the largest centre-line q6 in the flowing layer (below H − 2);
//   surface order       the mean centre-line q6 over the bins within 2 d below H;
//   ordering front      the highest y below H where the centre-line q6 ≥ 0.5 (0: nowhere);
//   walls against centre the mean q6 of the two wall columns and of the centre line over the
//                       flowing layer;
// and from the fit in the paper's invariant measure: its Table I parameters and the model check
// (the fraction of flowing bins with μ and φ within ±10 %, fitting/model_check.hpp) on the fit's
// own bins (the paper's check: its verdict) and on those of the held-out scenes.
// Each claim's verdict rule is stated in the table's row.
#include <string>
#include <vector>

#include "granflow/fitting/bin_selection.hpp"
#include "granflow/fitting/model_check.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::pipeline {

enum class Verdict { reproduced, partly, not_reproduced };
const char* name_of(Verdict verdict);

struct PaperClaim {
  std::string source;    // "Fig. 3a", "Table I", ...
  std::string claim;     // what the paper says
  std::string measured;  // granflow's numbers
  Verdict verdict;
  std::string rule;      // when it counts as reproduced
};

// The claims on the series (steady profiles; those not at N = 4500, β = 28° are left out; of several
// at one μpw the last one given, so a caller lists a flow's states in time order), with the
// invariant-measure fit and its model check over the fit's flowing bins (in sample) and over the
// held-out scenes' flowing bins. Throws bad_input if the series lacks either end case
// (μpw = 1e-4 and 0.15).
std::vector<PaperClaim> paper_claims(const std::vector<const io::Profiles*>& steady,
                                     const fitting::RheologyFile& invariant_fit, const fitting::ModelCheck& in_sample,
                                     const fitting::ModelCheck& held_out);

// The paper's model check (fitting/model_check.hpp, ±10 %) of a rheology over the flowing bins of
// the steady profiles among these (sources name them), in the invariant measure, selected by the
// rules: the held-out counterpart of the check on a fit's own bins.
fitting::ModelCheck model_check_of(const std::vector<const io::Profiles*>& profiles,
                                   const std::vector<std::string>& sources, const fitting::Rheology& rheology,
                                   const fitting::SelectionRules& rules);

// The same as a markdown table.
std::string paper_claims_table(const std::vector<PaperClaim>& claims);

// The measures above, for one profile (public for the tests).
struct CentreLineMeasures {
  double top = 0.0;                // H
  double fixed_bed = 0.0;          // h_b
  double max_vx = 0.0;
  double bagnold_deviation = 0.0;
  double phi_depth_trend = 0.0;
  double layering = 0.0;
  double mid_layer_q6 = 0.0;
  double surface_q6 = 0.0;
  double ordering_front = 0.0;
  double wall_q6 = 0.0, centre_q6 = 0.0;
};
CentreLineMeasures centre_line_measures(const io::Profiles& profile);

}  // namespace granflow::pipeline
