#include "granflow/pipeline/leave_one_out.hpp"

#include <filesystem>

#include "granflow/io/scene_comparison.hpp"
#include "granflow/pipeline/nonlocal_amplitude_fit.hpp"
#include "granflow/pipeline/shipped_data.hpp"

namespace granflow::pipeline {

std::vector<std::size_t> fit_without(const std::vector<const io::Profiles*>& profiles, const io::Scene& flow) {
  std::vector<std::size_t> others;
  for (std::size_t r = 0; r < profiles.size(); ++r)
    if (!io::same_flow(profiles[r]->scene, flow)) others.push_back(r);
  return others;
}

std::vector<std::size_t> fit_without(const std::vector<const io::Profiles*>& profiles, std::size_t left_out) {
  return fit_without(profiles, profiles[left_out]->scene);
}

RheologyFitSettings fold_settings(const RheologyFitSettings& settings, const io::Scene& flow) {
  RheologyFitSettings fold = settings;
  fold.creep_profiles.clear();
  fold.creep_sources.clear();
  for (std::size_t c = 0; c < settings.creep_profiles.size(); ++c)
    if (!io::same_flow(settings.creep_profiles[c]->scene, flow))
      fold.creep_profiles.push_back(settings.creep_profiles[c]), fold.creep_sources.push_back(settings.creep_sources[c]);
  return fold;
}

NamedValidation leave_flow_out(const std::vector<const io::Profiles*>& profiles, const std::vector<std::string>& sources,
                               const io::Profiles& target, const std::string& source, fitting::FrictionMeasure measure,
                               const RheologyFitSettings& settings, const ValidationOptions& options) {
  std::vector<const io::Profiles*> others;
  std::vector<std::string> other_sources;
  for (const std::size_t r : fit_without(profiles, target.scene))
    others.push_back(profiles[r]), other_sources.push_back(sources[r]);
  const ProfilesFit fit = fit_steady_profiles(others, other_sources, measure, fold_settings(settings, target.scene));
  return {std::filesystem::path(source).stem().string(), validate_profiles_in_table(target, fit.result.file, source, options)};
}

std::vector<NamedValidation> leave_one_out(const std::vector<const io::Profiles*>& profiles,
                                           const std::vector<std::string>& sources,
                                           fitting::FrictionMeasure measure, const RheologyFitSettings& settings,
                                           const ValidationOptions& options,
                                           const std::vector<std::size_t>& left_out_only) {
  std::vector<std::size_t> rows_for = left_out_only;
  if (rows_for.empty())
    for (std::size_t r = 0; r < profiles.size(); ++r) rows_for.push_back(r);
  std::vector<NamedValidation> rows;
  for (const std::size_t left_out : rows_for)
    rows.push_back(leave_flow_out(profiles, sources, *profiles[left_out], sources[left_out], measure, settings, options));
  return rows;
}

std::vector<HeldOutBed> held_out_beds(const std::vector<const io::Profiles*>& profiles,
                                      const std::vector<std::string>& sources,
                                      const std::vector<const io::Profiles*>& targets,
                                      const std::vector<std::string>& target_sources, const RheologyFitSettings& settings) {
  const auto make_nonlocal = [](io::Scene& s) { s.continuum.rheology = io::RheologyModel::nonlocal; };
  const ProfilesSet nonlocal = with_scene_change(profiles, sources, make_nonlocal);
  RheologyFitSettings local_settings = settings, nonlocal_settings = settings;
  local_settings.fit_nonlocal_amplitude = false;
  nonlocal_settings.fit_nonlocal_amplitude = true;
  std::vector<HeldOutBed> beds;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const io::Profiles& target = *targets[t];
    if (target.steady_state != io::SteadyState::reached || creeping_bins(target).size() < kMinCreepingBins) continue;
    io::Profiles nonlocal_target = target;
    make_nonlocal(nonlocal_target.scene);
    beds.push_back({targets[t],
                    leave_flow_out(profiles, sources, target, target_sources[t], fitting::FrictionMeasure::continuum,
                                   local_settings),
                    leave_flow_out(nonlocal.pointers(), sources, nonlocal_target, target_sources[t],
                                   fitting::FrictionMeasure::continuum, nonlocal_settings)});
  }
  return beds;
}

}  // namespace granflow::pipeline
