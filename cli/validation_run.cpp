#include "validation_run.hpp"

#include <cmath>
#include <cstdio>

#include "granflow/fitting/wall_friction.hpp"
#include "granflow/io/error.hpp"
#include "table_cell.hpp"

namespace granflow::cli {

ValidationRun validate_profiles(const io::Profiles& profiles, const fitting::RheologyFile& rheology,
                                const std::string& source) {
  continuum::Q6Source q6 = continuum::q6_from_profile_map(profiles);
  const double mu_pw = profiles.scene.channel.wall_friction;
  io::Scene scene = profiles.scene;
  scene.channel.wall_friction = fitting::continuum_wall_friction(rheology, mu_pw);
  ValidationRun run;
  run.wall_friction = scene.channel.wall_friction;
  run.prediction = continuum::predict(scene, rheology.rheology, q6);
  run.report = continuum::compare_with_dem(profiles, run.prediction.field);

  const Eigen::VectorXd& sets = profiles.set_flow_rate;
  if (sets.size() >= 2) {
    const double n = double(sets.size()), mean = sets.mean();
    const double variance = (sets.array() - mean).square().sum() / (n - 1.0);
    run.flow_rate_dem_error = std::sqrt(variance / n) / mean;
  }

  fitting::WallBins wall;
  wall.add(profiles, source);
  if (!wall.wall_stress.empty()) run.dem_wall_friction = fitting::wall_friction_ratio(wall).value * mu_pw;
  if (std::isfinite(run.dem_wall_friction)) {
    io::Scene own = profiles.scene;
    own.channel.wall_friction = run.dem_wall_friction;
    run.flow_rate_error_own_wall =
        continuum::compare_with_dem(profiles, continuum::predict(own, rheology.rheology, q6).field).flow_rate_rel_error;
  }

  const auto& ratio = rheology.wall_friction_ratio;
  if (ratio && ratio->standard_error > 0.0 && !wall.wall_stress.empty()) {
    auto flow_rate_at = [&](double r) {
      scene.channel.wall_friction = r * mu_pw;
      return continuum::predict(scene, rheology.rheology, q6).flow_rate;
    };
    const double low = flow_rate_at(ratio->value - ratio->standard_error);
    const double high = flow_rate_at(ratio->value + ratio->standard_error);
    // The same relative change on the DEM's bins as on the continuum's grid.
    run.flow_rate_wall_error = 0.5 * std::abs(low - high) / run.prediction.flow_rate *
                               run.report.flow_rate_continuum / run.report.flow_rate_dem;
  }
  return run;
}

ValidationRun validate_profiles_in_table(const io::Profiles& profiles, const fitting::RheologyFile& rheology,
                                         const std::string& source) {
  try {
    return validate_profiles(profiles, rheology, source);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::no_solution) throw;
    ValidationRun failed;
    failed.failure = e.what();
    return failed;
  }
}

nlohmann::json validation_json(const ValidationRun& run) {
  const continuum::ValidationReport& r = run.report;
  auto number_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"continuum_wall_friction", run.wall_friction},
          {"dem_wall_friction", number_or_null(run.dem_wall_friction)},
          {"flow_rate_wall_error", number_or_null(run.flow_rate_wall_error)},
          {"flow_rate_dem_error", number_or_null(run.flow_rate_dem_error)},
          {"flow_rate_error_own_wall", number_or_null(run.flow_rate_error_own_wall)},
          {"vx_rel_l2", r.vx_rel_l2},
          {"centreline_rel_l2", r.centreline_rel_l2},
          {"flow_rate_rel_error", r.flow_rate_rel_error},
          {"phi_rel_l2", r.phi_rel_l2},
          {"flow_rate_dem", r.flow_rate_dem},
          {"flow_rate_continuum", r.flow_rate_continuum},
          {"fixed_bed_dem", r.fixed_bed_dem},
          {"fixed_bed_continuum", r.fixed_bed_continuum},
          {"flowing_bins", r.flowing_bins},
          {"height_continuum", run.prediction.height},
          {"outcome", continuum::outcome_name(run.prediction.outcome)}};
}

void print_validation_table(const std::vector<std::pair<std::string, ValidationRun>>& runs) {
  // mu_w: the continuum's wall friction; DEM: the profile's own τw/P_h; ±Q(mu_w): the flow-rate
  // error's standard error from the wall ratio's; ±Q(sets): the DEM flow rate's over its sets;
  // Q DEM mu_w: the flow-rate error with the continuum's μw set to the profile's own.
  std::printf("%-44s %6s %6s %9s %9s %9s %8s %8s %10s %9s %9s %9s %7s %7s\n", "profiles", "mu_w", "DEM", "vx L2",
              "centre L2", "Q error", "±Q(mu_w)", "±Q(sets)", "Q DEM mu_w", "phi L2", "Q DEM", "Q cont.", "bed DEM",
              "bed c.");
  for (const auto& [name, run] : runs) {
    if (!run.failure.empty()) {
      std::printf("%-44s %s\n", name.c_str(), run.failure.c_str());
      continue;
    }
    const continuum::ValidationReport& r = run.report;
    std::printf("%-44s %6.3g %6s %8.1f%% %8.1f%% %+8.1f%% %8s %8s %10s %8.1f%% %9.4g %9.4g %7.2f %7.2f\n",
                name.c_str(), run.wall_friction, table_cell(run.dem_wall_friction, "%.3g").c_str(), 100 * r.vx_rel_l2,
                100 * r.centreline_rel_l2, 100 * r.flow_rate_rel_error,
                table_cell(100 * run.flow_rate_wall_error, "%.1f%%").c_str(),
                table_cell(100 * run.flow_rate_dem_error, "%.1f%%").c_str(),
                table_cell(100 * run.flow_rate_error_own_wall, "%+.1f%%").c_str(), 100 * r.phi_rel_l2, r.flow_rate_dem,
                r.flow_rate_continuum, r.fixed_bed_dem, r.fixed_bed_continuum);
  }
}

}  // namespace granflow::cli
