#include "validation_table.hpp"

#include <cmath>

#include "table_cell.hpp"

namespace granflow::cli {

nlohmann::json validation_json(const pipeline::ValidationRun& run) {
  const continuum::ValidationReport& r = run.report;
  auto number_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json result = {{"continuum_wall_friction", run.wall_friction},
          {"dem_wall_friction", number_or_null(run.dem_wall_friction)},
          {"flow_rate_wall_error", number_or_null(run.flow_rate_wall_error)},
          {"flow_rate_dem_error", number_or_null(run.flow_rate_dem_error)},
          {"flow_rate_error_own_wall", number_or_null(run.flow_rate_error_own_wall)},
          {"vx_rel_l2", r.vx_rel_l2},
          {"centreline_rel_l2", r.centreline_rel_l2},
          {"flow_rate_rel_error", r.flow_rate_rel_error},
          {"phi_rel_l2", r.phi_rel_l2},
          {"q6_rms", number_or_null(r.q6_rms)},
          {"flow_rate_continuum_std", number_or_null(run.flow_rate_continuum_std)},
          {"flow_rate_within_2sigma",
           run.flow_rate_within_2sigma ? nlohmann::json(*run.flow_rate_within_2sigma) : nlohmann::json(nullptr)},
          {"flow_rate_dem", r.flow_rate_dem},
          {"flow_rate_continuum", r.flow_rate_continuum},
          {"fixed_bed_dem", r.fixed_bed_dem},
          {"fixed_bed_continuum", r.fixed_bed_continuum},
          {"flowing_bins", r.flowing_bins},
          {"height_continuum", run.prediction.height},
          {"outcome", continuum::outcome_name(run.prediction.outcome)}};
  // The creeping tail at 2, 4, 6 d below the DEM's fixed-bed top: tail_vx_dem_2d, tail_vx_continuum_2d, ...
  for (std::size_t t = 0; t < continuum::kTailDepths.size(); ++t) {
    const std::string depth = std::to_string(int(continuum::kTailDepths[t])) + "d";
    result["tail_vx_dem_" + depth] = number_or_null(r.tail_dem[t]);
    result["tail_vx_continuum_" + depth] = number_or_null(r.tail_continuum[t]);
  }
  if (run.prediction.nonlocal_amplitude > 0.0) result["nonlocal_amplitude"] = run.prediction.nonlocal_amplitude;
  if (std::isfinite(run.prediction.nonlocal_amplitude_ordered))
    result["nonlocal_amplitude_ordered"] = run.prediction.nonlocal_amplitude_ordered;
  return result;
}

void print_validation_table(const std::vector<pipeline::NamedValidation>& rows, std::FILE* out) {
  // mu_w: the continuum's wall friction; DEM: the profile's own τw/P_h; ±Q(mu_w): the flow-rate
  // error's standard error from the wall ratio's; ±Q(sets): the DEM flow rate's over its sets;
  // Q DEM mu_w: the flow-rate error with the continuum's μw set to the profile's own; q6 RMS: the
  // order map's error over the flowing bins (about 0 with the DEM's own map); ±Q(fit): the
  // prediction band's σ_Q relative to Q_DEM, and whether Q_DEM lies within 2σ (with its set error).
  std::fprintf(out, "%-44s %6s %6s %9s %9s %9s %8s %8s %10s %9s %9s %9s %7s %7s %6s %8s %5s\n", "profiles", "mu_w",
              "DEM", "vx L2", "centre L2", "Q error", "±Q(mu_w)", "±Q(sets)", "Q DEM mu_w", "phi L2", "Q DEM", "Q cont.",
              "bed DEM", "bed c.", "q6 RMS", "±Q(fit)", "in 2σ");
  for (const auto& [name, run] : rows) {
    if (!run.failure.empty()) {
      std::fprintf(out, "%-44s %s\n", name.c_str(), run.failure.c_str());
      continue;
    }
    const continuum::ValidationReport& r = run.report;
    const char* within = !run.flow_rate_within_2sigma ? "-" : *run.flow_rate_within_2sigma ? "yes" : "no";
    std::fprintf(out, "%-44s %6.3g %6s %8.1f%% %8.1f%% %+8.1f%% %8s %8s %10s %8.1f%% %9.4g %9.4g %7.2f %7.2f %6s %8s %5s\n",
                name.c_str(), run.wall_friction, table_cell(run.dem_wall_friction, "%.3g").c_str(), 100 * r.vx_rel_l2,
                100 * r.centreline_rel_l2, 100 * r.flow_rate_rel_error,
                table_cell(100 * run.flow_rate_wall_error, "%.1f%%").c_str(),
                table_cell(100 * run.flow_rate_dem_error, "%.1f%%").c_str(),
                table_cell(100 * run.flow_rate_error_own_wall, "%+.1f%%").c_str(), 100 * r.phi_rel_l2, r.flow_rate_dem,
                r.flow_rate_continuum, r.fixed_bed_dem, r.fixed_bed_continuum, table_cell(r.q6_rms, "%.3f").c_str(),
                table_cell(100 * run.flow_rate_continuum_std / r.flow_rate_dem, "%.1f%%").c_str(), within);
  }
}

}  // namespace granflow::cli
