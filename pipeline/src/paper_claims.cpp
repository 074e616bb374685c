#include "granflow/pipeline/paper_claims.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "granflow/continuum/validation.hpp"
#include "granflow/fitting/profile_data.hpp"
#include "granflow/io/error.hpp"

namespace granflow::pipeline {
namespace {

std::string format(const char* spec, double value) {
  char text[64];
  std::snprintf(text, sizeof text, spec, value);
  return text;
}

// "a, b, c" of the values by μpw, e.g. "1e-4: 41.8, 0.01: 35.9".
std::string by_wall_friction(const std::map<double, CentreLineMeasures>& series, double CentreLineMeasures::*field,
                             const char* spec) {
  std::string text;
  for (const auto& [mu_pw, m] : series)
    text += (text.empty() ? "" : ", ") + format("%g", mu_pw) + ": " + format(spec, m.*field);
  return text;
}

// The largest value of a measure over the runs with μpw ≥ from.
double largest_from(const std::map<double, CentreLineMeasures>& series, double from, double CentreLineMeasures::*field) {
  double largest = 0.0;
  for (const auto& [mu_pw, m] : series)
    if (mu_pw >= from) largest = std::max(largest, m.*field);
  return largest;
}

// Mean of v over the bins i with lo ≤ y_i < hi (NaN bins left out; NaN when none).
double mean_over(const Eigen::VectorXd& y, const Eigen::VectorXd& v, double lo, double hi) {
  double sum = 0.0;
  int n = 0;
  for (Eigen::Index i = 0; i < y.size(); ++i)
    if (y[i] >= lo && y[i] < hi && std::isfinite(v[i])) sum += v[i], ++n;
  return n ? sum / n : NAN;
}

}  // namespace

const char* name_of(Verdict verdict) {
  switch (verdict) {
    case Verdict::reproduced: return "reproduced";
    case Verdict::partly: return "partly";
    case Verdict::not_reproduced: return "not reproduced";
  }
  return "?";
}

CentreLineMeasures centre_line_measures(const io::Profiles& p) {
  using continuum::centre_line;
  CentreLineMeasures m;
  const Eigen::VectorXd& y = p.y;
  const Eigen::VectorXd phi = centre_line(p.z, p.field("phi")), vx = centre_line(p.z, p.field("vx"));
  const double dy = p.ny() > 1 ? y[1] - y[0] : 1.0;
  for (Eigen::Index i = 0; i < y.size(); ++i)
    if (phi[i] >= continuum::kMaterialVolumeFraction) m.top = y[i] + 0.5 * dy;
  m.fixed_bed = continuum::dem_fixed_bed(p);
  const double lo = m.fixed_bed + 1.0, hi = m.top - 1.0;  // the flowing layer
  for (Eigen::Index i = 0; i < y.size(); ++i)
    if (y[i] < m.top && std::isfinite(vx[i])) m.max_vx = std::max(m.max_vx, vx[i]);

  // Bagnold: min ‖vx − v0 − c s(y)‖² over (v0, c), s = H^{3/2} − (H − y)^{3/2}, below H − 1.
  double n = 0, ss = 0, sv = 0, s2 = 0, sv2 = 0, vv = 0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (y[i] >= hi || !std::isfinite(vx[i])) continue;
    const double s = std::pow(m.top, 1.5) - std::pow(m.top - y[i], 1.5);
    n += 1, ss += s, sv += vx[i], s2 += s * s, sv2 += s * vx[i], vv += vx[i] * vx[i];
  }
  const double c = (n * sv2 - ss * sv) / (n * s2 - ss * ss), v0 = (sv - c * ss) / n;
  double residual = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (y[i] >= hi || !std::isfinite(vx[i])) continue;
    const double r = vx[i] - v0 - c * (std::pow(m.top, 1.5) - std::pow(m.top - y[i], 1.5));
    residual += r * r;
  }
  m.bagnold_deviation = std::sqrt(residual / vv);

  const double middle = 0.5 * (lo + hi);
  m.phi_depth_trend = mean_over(y, phi, lo, middle) - mean_over(y, phi, middle, hi);

  // Layering: std/mean of n(y) in the fine bins of the flowing layer.
  const Eigen::VectorXd fine = centre_line(p.z, p.fine_number_density);
  double fn = 0, fs = 0, fs2 = 0;
  for (Eigen::Index i = 0; i < p.fine_y.size(); ++i)
    if (p.fine_y[i] >= lo && p.fine_y[i] < hi) fn += 1, fs += fine[i], fs2 += fine[i] * fine[i];
  const double fine_mean = fs / fn;
  m.layering = std::sqrt(std::max(0.0, fs2 / fn - fine_mean * fine_mean)) / fine_mean;

  const Eigen::VectorXd q6 = centre_line(p.z, p.field("q6"));
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (y[i] >= lo && y[i] < m.top - 2.0 && std::isfinite(q6[i])) m.mid_layer_q6 = std::max(m.mid_layer_q6, q6[i]);
    if (y[i] < m.top && std::isfinite(q6[i]) && q6[i] >= 0.5) m.ordering_front = y[i];
  }
  m.surface_q6 = mean_over(y, q6, m.top - 2.0, m.top);
  const io::SectionMap& q6_map = p.field("q6");
  const Eigen::VectorXd walls = 0.5 * (q6_map.col(0) + q6_map.col(q6_map.cols() - 1));
  m.wall_q6 = mean_over(y, walls, lo, hi);
  m.centre_q6 = mean_over(y, q6, lo, hi);
  return m;
}

std::vector<PaperClaim> paper_claims(const std::vector<const io::Profiles*>& steady,
                                     const fitting::RheologyFile& fit, const fitting::ModelCheck& check,
                                     const fitting::ModelCheck& held_out) {
  std::map<double, CentreLineMeasures> series;  // by μpw
  for (const io::Profiles* p : steady)
    if (p->scene.particles.count == 4500 && p->scene.channel.inclination_deg == 28.0)
      series[p->scene.channel.wall_friction] = centre_line_measures(*p);
  if (!series.count(1e-4) || !series.count(0.15))
    throw Error("paper claims: the steady series needs both end cases, mu_pw = 1e-4 and 0.15");
  const CentreLineMeasures& low = series.at(1e-4);
  const CentreLineMeasures& high = series.at(0.15);
  std::vector<double> max_vx, front;  // in the order of μpw
  for (const auto& [w, m] : series) max_vx.push_back(m.max_vx), front.push_back(m.ordering_front);
  auto verdict = [](bool yes, bool partly = false) {
    return yes ? Verdict::reproduced : partly ? Verdict::partly : Verdict::not_reproduced;
  };
  std::vector<PaperClaim> claims;

  // Fig. 3a, low μpw: the Bagnold profile.
  std::vector<double> low_deviation;
  std::string bagnold;
  for (const auto& [w, m] : series)
    if (w <= 0.01) low_deviation.push_back(m.bagnold_deviation), bagnold += (bagnold.empty() ? "" : ", ") + format("%g", w) + ": " + format("%.1f %%", 100 * m.bagnold_deviation);
  const double worst_low = *std::max_element(low_deviation.begin(), low_deviation.end());
  claims.push_back({"Fig. 3a", "at low μpw (1e-4, 0.01) the centre-line velocity is the Bagnold profile",
                    "deviation from the best Bagnold profile with slip: " + bagnold + "; at μpw = 0.15: " +
                        format("%.1f %%", 100 * high.bagnold_deviation),
                    verdict(worst_low <= 0.05), "deviation ≤ 5 % at μpw ≤ 0.01"});
  // Fig. 3a: the maximum velocity falls as μpw rises.
  bool falling = true;
  for (std::size_t i = 1; i < max_vx.size(); ++i) falling = falling && max_vx[i] < max_vx[i - 1];
  claims.push_back({"Fig. 3a", "the maximum velocity falls as μpw rises",
                    "centre-line max vx: " + by_wall_friction(series, &CentreLineMeasures::max_vx, "%.1f"),
                    verdict(falling), "falls from each μpw to the next"});
  // Figs. 2b, 3a: a fixed bed at high μpw.
  claims.push_back({"Figs. 2b, 3a", "a fixed bed forms near the base at high μpw (0.15), none at low",
                    "fixed-bed top (vx < 2 % of the surface's): " +
                        by_wall_friction(series, &CentreLineMeasures::fixed_bed, "%.1f d"),
                    verdict(high.fixed_bed >= 5.0 && low.fixed_bed <= 1.0), "≥ 5 d at 0.15, ≤ 1 d at 1e-4"});
  // Fig. 2: compaction by ≈ 7 d.
  const double compaction = low.top - high.top;
  claims.push_back({"Fig. 2", "the layer compacts by ≈ 7 d from μpw = 1e-4 to 0.15",
                    format("%.1f d", compaction) + " (top " + format("%.1f", low.top) + " → " + format("%.1f", high.top) + ")",
                    verdict(std::abs(compaction - 7.0) <= 1.5, compaction > 0.0), "within 1.5 d of 7 d (partly: any compaction)"});
  // Fig. 3b: φ uniform at low μpw, rising with depth at high.
  claims.push_back({"Fig. 3b", "φ is uniform in depth at low μpw and increases with depth at high μpw",
                    "φ(lower half) − φ(upper half) of the flowing layer: " +
                        by_wall_friction(series, &CentreLineMeasures::phi_depth_trend, "%+.3f"),
                    verdict(std::abs(low.phi_depth_trend) <= 0.01 && high.phi_depth_trend >= 0.02),
                    "\\|Δφ\\| ≤ 0.01 at 1e-4, Δφ ≥ 0.02 at 0.15"});
  // Fig. 3c: layering.
  const double most_layered = largest_from(series, 0.1, &CentreLineMeasures::layering);
  claims.push_back({"Fig. 3c", "n(y) shows layering at high μpw and none at low",
                    "std/mean of n(y) in 0.05 d bins over the flowing layer: " +
                        by_wall_friction(series, &CentreLineMeasures::layering, "%.2f"),
                    verdict(most_layered >= 2.0 * low.layering), "at some μpw ≥ 0.1 at least twice that at 1e-4"});
  // Fig. 3d: q6 ≈ 1 mid-layer at high μpw.
  const double best_mid = largest_from(series, 0.1, &CentreLineMeasures::mid_layer_q6);
  claims.push_back({"Fig. 3d", "near-perfect in-plane order (q6 ≈ 1) in the middle of the flowing layer at μpw ≥ 0.1",
                    "largest centre-line q6 of the flowing layer: " +
                        by_wall_friction(series, &CentreLineMeasures::mid_layer_q6, "%.2f"),
                    verdict(best_mid >= 0.93, best_mid >= 0.8), "≥ 0.93 at some μpw ≥ 0.1 (partly: ≥ 0.8)"});
  // Fig. 3d: disordered surface.
  const double surface = largest_from(series, 0.1, &CentreLineMeasures::surface_q6);
  claims.push_back({"Fig. 3d", "the material is disordered near the free surface",
                    "mean centre-line q6 within 2 d of the surface: " +
                        by_wall_friction(series, &CentreLineMeasures::surface_q6, "%.2f"),
                    verdict(surface < 0.2), "< 0.2 at every μpw ≥ 0.1"});
  // Fig. 3d: the ordering front rises with μpw.
  bool rising = true;
  for (std::size_t i = 1; i < front.size(); ++i) rising = rising && front[i] >= front[i - 1];
  claims.push_back({"Fig. 3d", "the ordering front reaches higher as μpw rises",
                    "highest centre-line bin with q6 ≥ 0.5: " +
                        by_wall_friction(series, &CentreLineMeasures::ordering_front, "%.1f"),
                    verdict(rising), "never lower at a larger μpw"});
  // Fig. 4: order highest at the walls (μpw = 0.1).
  if (series.count(0.1)) {
    const CentreLineMeasures& base = series.at(0.1);
    claims.push_back({"Fig. 4", "at μpw = 0.1 the order is highest beside the sidewalls",
                      "mean q6 over the flowing layer: wall columns " + format("%.2f", base.wall_q6) + ", centre line " +
                          format("%.2f", base.centre_q6),
                      verdict(base.wall_q6 > base.centre_q6), "walls above the centre"});
  }
  // Fig. 5, Table I: lower μ and higher φ when ordered.
  const fitting::RheologyParameters& d = fit.rheology.disordered;
  const fitting::RheologyParameters& o = fit.rheology.ordered;
  claims.push_back({"Fig. 5a, Table I", "ordering lowers the friction (μs 0.38 → 0.33, μm 0.73 → 0.56)",
                    "μs " + format("%.3f", d.mu_s) + " → " + format("%.3f", o.mu_s) + ", μm " + format("%.3f", d.mu_m) +
                        " → " + format("%.3f", o.mu_m) + " (invariant measure)",
                    verdict(o.mu_s < d.mu_s && o.mu_m < d.mu_m), "both lower when ordered"});
  claims.push_back({"Fig. 5b, Table I", "ordering raises the packing (φmax 0.59 → 0.67)",
                    "φmax " + format("%.3f", d.phi_max) + " → " + format("%.3f", o.phi_max),
                    verdict(o.phi_max >= d.phi_max + 0.04, o.phi_max > d.phi_max),
                    "higher by ≥ 0.04 (partly: higher)"});
  // Fig. 6: the model within ±10 %.
  claims.push_back({"Fig. 6", "the q6-weighted model gives μ and φ within ±10 % for all bins",
                    format("%.0f %%", 100 * check.mu_within) + " of " + std::to_string(check.n_bins) +
                        " flowing bins within 10 % in μ, " + format("%.0f %%", 100 * check.phi_within) + " in φ, " +
                        format("%.0f %%", 100 * check.both_within) + " in both (in sample); held out: " +
                        format("%.0f %%", 100 * held_out.mu_within) + ", " + format("%.0f %%", 100 * held_out.phi_within) +
                        ", " + format("%.0f %%", 100 * held_out.both_within) + " of " + std::to_string(held_out.n_bins),
                    verdict(check.both_within >= 0.95, check.both_within >= 0.75),
                    "≥ 95 % of the fit's bins in both (partly: ≥ 75 %)"});
  return claims;
}

fitting::ModelCheck model_check_of(const std::vector<const io::Profiles*>& profiles,
                                   const std::vector<std::string>& sources, const fitting::Rheology& rheology,
                                   const fitting::SelectionRules& rules) {
  fitting::FitData bins;
  for (std::size_t r = 0; r < profiles.size(); ++r) {
    if (profiles[r]->steady_state != io::SteadyState::reached) continue;
    const fitting::FitData more = fitting::profile_bins(*profiles[r], sources[r], fitting::FrictionMeasure::invariant);
    bins.insert(bins.end(), more.begin(), more.end());
  }
  return fitting::check_model(rheology, fitting::select_bins(bins, rules).flowing, 0.1);
}

std::string paper_claims_table(const std::vector<PaperClaim>& claims) {
  std::string t = "| paper | claim | granflow (shipped data) | verdict | reproduced when |\n|---|---|---|---|---|\n";
  for (const PaperClaim& c : claims)
    t += "| " + c.source + " | " + c.claim + " | " + c.measured + " | " + name_of(c.verdict) + " | " + c.rule + " |\n";
  return t;
}

}  // namespace granflow::pipeline
