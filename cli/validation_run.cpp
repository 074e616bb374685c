#include "validation_run.hpp"

#include <cmath>
#include <cstdio>

namespace granflow::cli {

ValidationRun validate_profiles(const io::Profiles& profiles, const fitting::RheologyFile& rheology) {
  continuum::Q6Source q6 = continuum::q6_from_profile_map(profiles);
  io::Scene scene = profiles.scene;
  scene.channel.wall_friction = fitting::continuum_wall_friction(rheology, scene.channel.wall_friction);
  ValidationRun run;
  run.wall_friction = scene.channel.wall_friction;
  run.prediction = continuum::predict(scene, rheology.rheology, q6);
  run.report = continuum::compare_with_dem(profiles, run.prediction.field);
  return run;
}

nlohmann::json validation_json(const ValidationRun& run) {
  const continuum::ValidationReport& r = run.report;
  return {{"continuum_wall_friction", run.wall_friction},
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
  std::printf("%-44s %6s %9s %9s %9s %9s %9s %9s %7s %7s\n", "profiles", "mu_w", "vx L2", "centre L2", "Q error",
              "phi L2", "Q DEM", "Q cont.", "bed DEM", "bed c.");
  for (const auto& [name, run] : runs) {
    const continuum::ValidationReport& r = run.report;
    std::printf("%-44s %6.3g %8.1f%% %8.1f%% %+8.1f%% %8.1f%% %9.4g %9.4g %7.2f %7.2f\n", name.c_str(), run.wall_friction,
                100 * r.vx_rel_l2,
                100 * r.centreline_rel_l2, 100 * r.flow_rate_rel_error, 100 * r.phi_rel_l2, r.flow_rate_dem,
                r.flow_rate_continuum, r.fixed_bed_dem, r.fixed_bed_continuum);
  }
}

}  // namespace granflow::cli
