#include "granflow/fitting/bin_selection.hpp"

#include <sstream>

#include "granflow/io/error.hpp"

namespace granflow::fitting {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A std that was never measured (CSV without the column) is not undefined; a NaN one is.
bool undefined(const FitBin& b) {
  auto nan = [](double v) { return std::isnan(v); };
  auto nan_std = [](const std::optional<double>& v) { return v && std::isnan(*v); };
  return nan(b.I) || nan(b.mu) || nan(b.phi) || nan(b.q6) || nan_std(b.mu_std) || nan_std(b.phi_std);
}

}  // namespace

void validate(const SelectionRules& r) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw Error("fit: " + what);
  };
  need(r.disordered_q6_max >= 0.0 && r.disordered_q6_max <= 1.0, "the disordered q6 threshold must be in [0, 1]");
  need(r.ordered_q6_min >= 0.0 && r.ordered_q6_min <= 1.0, "the ordered q6 threshold must be in [0, 1]");
  need(r.disordered_q6_max <= r.ordered_q6_min, "the disordered q6 threshold (" + number(r.disordered_q6_max) +
                                                    ") must not exceed the ordered one (" + number(r.ordered_q6_min) + ")");
  need(r.I_floor >= 0.0, "the I floor must not be negative");
  need(r.base_exclusion >= 0.0, "the base exclusion distance must not be negative");
  need(r.surface_exclusion >= 0.0, "the free-surface exclusion distance must not be negative");
  need(r.wall_exclusion >= 0.0, "the sidewall exclusion distance must not be negative");
}

BinSelection select_bins(const FitData& bins, const SelectionRules& rules) {
  validate(rules);
  BinSelection s;
  s.total = bins.size();
  s.flowing.reserve(bins.size());
  RuleCount empty{"undefined: NaN in I, mu, phi, q6, mu_std or phi_std", 0};
  RuleCount still{"not flowing: I < " + number(rules.I_floor), 0};
  RuleCount base{"near the base: centre less than " + number(rules.base_exclusion) + " above y = 0", 0};
  RuleCount surface{"near the free surface: centre less than " + number(rules.surface_exclusion) + " below it", 0};
  RuleCount wall{"near a sidewall: centre less than " + number(rules.wall_exclusion) + " from it", 0};
  RuleCount partial{"partially ordered: " + number(rules.disordered_q6_max) + " <= q6 <= " +
                        number(rules.ordered_q6_min) + " (model check only)",
                    0};
  for (const FitBin& b : bins) {
    if (undefined(b)) ++empty.count;
    else if (!(b.I >= rules.I_floor)) ++still.count;
    else if (b.has_position() && b.height < rules.base_exclusion) ++base.count;
    else if (b.has_position() && b.depth < rules.surface_exclusion) ++surface.count;
    else if (b.has_position() && b.wall_distance < rules.wall_exclusion) ++wall.count;
    else {
      s.flowing.push_back(b);
      if (b.q6 < rules.disordered_q6_max) s.disordered.push_back(b);
      else if (b.q6 > rules.ordered_q6_min) s.ordered.push_back(b);
      else ++partial.count;
    }
  }
  s.dropped = {empty, still, base, surface, wall, partial};
  return s;
}

}  // namespace granflow::fitting
