#include "granflow/pipeline/validation_run.hpp"

#include <cmath>
#include <filesystem>

#include "granflow/fitting/wall_friction.hpp"
#include "granflow/io/error.hpp"

namespace granflow::pipeline {

const char* name_of(OrderSource source) { return source == OrderSource::dem ? "dem" : "closure"; }

OrderSource order_source_named(const std::string& name) {
  for (OrderSource s : {OrderSource::dem, OrderSource::closure})
    if (name == name_of(s)) return s;
  throw Error("--q6-source must be dem or closure (got \"" + name + "\")", ErrorKind::bad_input);
}

ValidationRun validate_profiles(const io::Profiles& profiles, const fitting::RheologyFile& rheology,
                                const std::string& source, const ValidationOptions& options) {
  const OrderSource order = options.order;
  const double mu_pw = profiles.scene.channel.wall_friction;
  if (order == OrderSource::closure && !rheology.order_closure)
    throw Error(rheology.source + ": no order_closure section to predict the q6 map from (refit with profiles at two "
                "or more wall frictions, or use --q6-source dem)",
                ErrorKind::bad_input);
  const continuum::Q6Source q6 = order == OrderSource::dem
                                     ? continuum::q6_from_profile_map(profiles)
                                     : continuum::q6_from_closure(*rheology.order_closure, mu_pw, rheology.source);
  io::Scene scene = fitting::continuum_scene(rheology, profiles.scene);
  ValidationRun run;
  run.wall_friction = scene.channel.wall_friction;
  run.prediction = continuum::predict(scene, rheology.rheology, q6);
  run.report = continuum::compare_with_dem(profiles, run.prediction.field);
  const bool lateral = scene.continuum.wall_law == io::WallLaw::lateral_stress;
  if (lateral) run.wall_friction = continuum::sliding_wall_friction(run.prediction);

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
    io::Scene own = scene;
    own.channel.wall_friction = run.dem_wall_friction;
    own.continuum.wall_law = io::WallLaw::constant_ratio;  // the DEM's own ratio, whatever the wall law
    run.flow_rate_error_own_wall =
        continuum::compare_with_dem(profiles, continuum::predict(own, rheology.rheology, q6).field).flow_rate_rel_error;
  }

  const auto& ratio = rheology.wall_friction_ratio;
  if (!lateral && ratio && ratio->standard_error > 0.0 && !wall.wall_stress.empty()) {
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
  if (options.band) {
    BandInputs inputs{profiles.scene, &rheology, q6, order == OrderSource::closure};
    run.band = prediction_band(inputs, run.prediction);
    // σ relative to the continuum's own Q, carried to its Q on the DEM's bins
    run.flow_rate_continuum_std = run.prediction.flow_rate > 0.0
                                      ? run.band->flow_rate_std / run.prediction.flow_rate * run.report.flow_rate_continuum
                                      : run.band->flow_rate_std;  // a static prediction: the band as it is
    const double dem_std = std::isfinite(run.flow_rate_dem_error) ? run.flow_rate_dem_error * run.report.flow_rate_dem : 0.0;
    run.flow_rate_within_2sigma =
        std::abs(run.report.flow_rate_continuum - run.report.flow_rate_dem) <=
        2.0 * std::hypot(run.flow_rate_continuum_std, dem_std);
  }
  return run;
}

ValidationRun validate_profiles_in_table(const io::Profiles& profiles, const fitting::RheologyFile& rheology,
                                         const std::string& source, const ValidationOptions& options) {
  try {
    return validate_profiles(profiles, rheology, source, options);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::no_solution) throw;
    ValidationRun failed;
    failed.failure = e.what();
    return failed;
  }
}

std::vector<NamedValidation> validate_each(const std::vector<const io::Profiles*>& profiles,
                                           const std::vector<std::string>& sources,
                                           const fitting::RheologyFile& rheology, const ValidationOptions& options) {
  std::vector<NamedValidation> rows;
  for (std::size_t r = 0; r < profiles.size(); ++r)
    rows.push_back({std::filesystem::path(sources[r]).stem().string(),
                    validate_profiles_in_table(*profiles[r], rheology, sources[r], options)});
  return rows;
}

}  // namespace granflow::pipeline
