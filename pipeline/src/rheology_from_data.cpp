#include "granflow/pipeline/rheology_from_data.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <set>

#include "granflow/fitting/profile_data.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/scene_comparison.hpp"

namespace granflow::pipeline {
namespace {

constexpr std::array<const char*, 2> kStateNames = {"disordered", "ordered"};

fitting::StateFit from_fallback(const char* name, const fitting::RheologyParameters& parameters) {
  fitting::StateFit fit;
  fit.name = name;
  fit.parameters = parameters;
  fit.standard_error.fill(std::numeric_limits<double>::quiet_NaN());
  fit.correlation.setConstant(std::numeric_limits<double>::quiet_NaN());
  return fit;
}

// When the measurement of a profiles file started (NaN if it does not say).
double measurement_start(const io::Profiles& profiles) {
  return profiles.measured("measurement_start", std::numeric_limits<double>::quiet_NaN());
}

// A profiles file's q6 map is a steady order field when its run reached a steady state (files
// not made by a DEM run say nothing and are taken as given). One flow has one steady order field:
// of two profiles of the same flow (io::same_flow) measured at different times, the later one
// (an earlier one can pass the steady-state test while its order is still growing).
void keep_if_steady(TrainingData& data, const io::Profiles& profiles, const std::string& source) {
  if (profiles.steady_state == io::SteadyState::not_reached || !profiles.mean.count("q6")) return;
  const double start = measurement_start(profiles);
  for (std::size_t k = 0; k < data.steady_profiles.size(); ++k) {
    const io::Profiles& kept = data.steady_profiles[k];
    const double kept_start = measurement_start(kept);
    if (!io::same_flow(kept.scene, profiles.scene)) continue;
    if (!std::isfinite(start) || !std::isfinite(kept_start) || start == kept_start) continue;  // which is later?
    if (start > kept_start) data.steady_profiles[k] = profiles, data.steady_sources[k] = source;
    return;
  }
  data.steady_profiles.push_back(profiles);
  data.steady_sources.push_back(source);
}

// Step 7: the closure needs two wall frictions (ℓ1 = dℓ/dμpw).
std::optional<OrderClosureFit> order_closure_of(const TrainingData& data, fitting::OrderClosureForm form) {
  std::set<double> wall_frictions;
  std::vector<const io::Profiles*> profiles;
  for (const io::Profiles& p : data.steady_profiles)
    wall_frictions.insert(p.scene.channel.wall_friction), profiles.push_back(&p);
  if (wall_frictions.size() < 2) return std::nullopt;
  return fit_order_closure(profiles, data.steady_sources, form);
}

// Step 6, the wall law that follows the flow: K*(I, q6) at the fitted states' q̄6, and the
// sliding fraction of the wall bins.
void add_wall_lateral_stress(const TrainingData& data, fitting::LateralStressForm form, RheologyFitResult& result) {
  if (data.wall.wall_stress.empty()) {
    result.lateral_stress_note = "no sliding wall bins (no profile with wall_friction >= 0.01) for the sliding fraction";
    return;
  }
  const fitting::WallFrictionRatio fraction = fitting::wall_sliding_fraction(data.wall);
  if (fraction.n_bins == 0) {
    result.lateral_stress_note = "no sliding wall bin has the walls' normal stress (stress_zz or the wall contacts)";
    return;
  }
  fitting::Rheology& rheology = result.file.rheology;
  try {
    rheology.lateral_stress_ratio =
        fitting::fit_lateral_stress_ratio(data.lateral_stress, rheology.disordered.q6, rheology.ordered.q6, form);
  } catch (const Error& e) {
    result.lateral_stress_note = e.what();
    return;
  }
  result.file.wall_sliding_fraction = fraction;
}

}  // namespace

TrainingData read_training_data(const std::vector<std::string>& paths, fitting::FrictionMeasure measure) {
  TrainingData data;
  data.measure = measure;
  for (const std::string& path : paths) {
    if (!fitting::is_csv_path(path)) {
      add_profiles(data, io::read_profiles(path), path);
      continue;
    }
    // CSV rows are bins in the measure they were written in; no wall bins, no q6 map.
    fitting::FitData more = fitting::read_fit_data(path, measure);
    data.bins.insert(data.bins.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  }
  return data;
}

void add_profiles(TrainingData& data, const io::Profiles& profiles, const std::string& source) {
  fitting::FitData more = fitting::profile_bins(profiles, source, data.measure);
  data.bins.insert(data.bins.end(), more.begin(), more.end());
  if (data.measure == fitting::FrictionMeasure::continuum) {
    data.wall.add(profiles, source);
    // a profile without σzz (another code's output) still fits; the wall law then lacks its bins
    if (profiles.mean.count("stress_zz") && profiles.std.count("stress_zz")) data.lateral_stress.add(profiles, source);
  }
  keep_if_steady(data, profiles, source);
}

TrainingData creeping_bed_profiles(const TrainingData& data, const RheologyFitSettings& settings) {
  TrainingData beds;
  beds.steady_profiles = data.steady_profiles;
  beds.steady_sources = data.steady_sources;
  for (std::size_t c = 0; c < settings.creep_profiles.size(); ++c) {
    const std::string& source = settings.creep_sources[c];
    if (std::find(beds.steady_sources.begin(), beds.steady_sources.end(), source) != beds.steady_sources.end())
      continue;  // an input passed again
    keep_if_steady(beds, *settings.creep_profiles[c], source);
  }
  return beds;
}

RheologyFitResult fit_rheology_file(const fitting::BinSelection& selection, const TrainingData& data,
                                    const RheologyFitSettings& settings) {
  const std::array<const fitting::FitData*, 2> bins = {&selection.disordered, &selection.ordered};
  const std::array<const fitting::RheologyParameters*, 2> fallback_parameters =
      settings.fallback ? std::array{&settings.fallback->rheology.disordered, &settings.fallback->rheology.ordered}
                        : std::array<const fitting::RheologyParameters*, 2>{nullptr, nullptr};

  // Steps 3–4: which states are fitted, then one fit over them (sharing needs both).
  RheologyFitResult result;
  std::vector<fitting::FitGroup> groups;
  for (std::size_t s = 0; s < 2; ++s) {
    if (settings.fallback && bins[s]->size() < settings.min_bins) result.sources[s] = StateSource::fallback;
    else groups.push_back({kStateNames[s], *bins[s]});
  }
  const std::vector<fitting::StateFit> fitted =
      groups.empty() ? std::vector<fitting::StateFit>{} : fitting::fit_rheology(groups, settings.fit);
  for (std::size_t s = 0, next = 0; s < 2; ++s)
    result.states[s] = result.sources[s] == StateSource::fitted ? fitted[next++]
                                                                 : from_fallback(kStateNames[s], *fallback_parameters[s]);

  // Step 5–6: the file.
  result.file = fitting::make_rheology_file(result.states[disordered], result.states[ordered]);
  result.file.measure = data.measure;
  if (!data.wall.wall_stress.empty()) result.file.wall_friction_ratio = fitting::wall_friction_ratio(data.wall);
  if (!(result.file.rheology.ordered.q6 > result.file.rheology.disordered.q6))
    throw Error("fit: the ordered bins' mean q6 does not exceed the disordered bins' (check the thresholds)");
  if (data.measure == fitting::FrictionMeasure::continuum) add_wall_lateral_stress(data, settings.lateral_stress_form, result);
  result.order_closure = order_closure_of(data, settings.order_closure_form);
  if (result.order_closure) {
    result.file.order_closure = result.order_closure->closure;
    result.file.order_closure_fit = result.order_closure->summary;
  }
  if (settings.fit_nonlocal_amplitude) {
    const TrainingData beds = creeping_bed_profiles(data, settings);
    std::vector<const io::Profiles*> steady;
    for (const io::Profiles& p : beds.steady_profiles) steady.push_back(&p);
    result.nonlocal_amplitude =
        fit_nonlocal_amplitude(steady, beds.steady_sources, result.file, settings.nonlocal_form, settings.progress);
    if (result.nonlocal_amplitude) result.file.nonlocal_amplitude = result.nonlocal_amplitude->amplitude;
  }
  return result;
}

ProfilesFit fit_steady_profiles(const std::vector<const io::Profiles*>& profiles,
                                const std::vector<std::string>& sources, fitting::FrictionMeasure measure,
                                const RheologyFitSettings& settings) {
  TrainingData data;
  data.measure = measure;
  for (std::size_t r = 0; r < profiles.size(); ++r)
    if (profiles[r]->steady_state == io::SteadyState::reached) add_profiles(data, *profiles[r], sources[r]);
  ProfilesFit fit;
  fit.selection = fitting::select_bins(data.bins, settings.rules);
  fit.result = fit_rheology_file(fit.selection, data, settings);
  return fit;
}

}  // namespace granflow::pipeline
