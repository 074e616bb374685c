#include "granflow/pipeline/shipped_data.hpp"

#include <algorithm>

#include "granflow/io/error.hpp"
#include "granflow/io/scene_comparison.hpp"

namespace granflow::pipeline {

namespace fs = std::filesystem;

std::vector<const io::Profiles*> ProfilesSet::pointers() const {
  std::vector<const io::Profiles*> p;
  for (const io::Profiles& profile : profiles) p.push_back(&profile);
  return p;
}

ProfilesSet with_scene_change(const std::vector<const io::Profiles*>& profiles, const std::vector<std::string>& paths,
                              const std::function<void(io::Scene&)>& change) {
  ProfilesSet changed;
  changed.paths = paths;
  for (const io::Profiles* p : profiles) {
    changed.profiles.push_back(*p);
    change(changed.profiles.back().scene);
  }
  return changed;
}

ProfilesSet read_profiles_in(const fs::path& folder) {
  std::vector<fs::path> files;
  if (fs::is_directory(folder))
    for (const auto& e : fs::directory_iterator(folder))
      if (e.path().extension() == ".h5") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ProfilesSet set;
  for (const fs::path& f : files) {
    set.paths.push_back(f.string());
    set.profiles.push_back(io::read_profiles(f.string()));
  }
  return set;
}

ShippedData read_shipped_data(const fs::path& data_folder) {
  ShippedData data;
  data.training = read_profiles_in(data_folder / "profiles");
  if (data.training.profiles.empty()) throw Error("demo: no profiles under " + (data_folder / "profiles").string());
  data.held_out = read_profiles_in(data_folder / "profiles/validation");
  data.later = read_profiles_in(data_folder / "profiles/later");
  for (const ProfilesSet* set : {&data.training, &data.held_out})
    for (std::size_t r = 0; r < set->profiles.size(); ++r)
      if (set->profiles[r].steady_state == io::SteadyState::reached)
        data.steady.push_back(&set->profiles[r]), data.steady_paths.push_back(set->paths[r]);
  return data;
}

RheologyFitSettings shipped_fit_settings(const fitting::RheologyFile& paper) {
  RheologyFitSettings settings;
  settings.fit.shared = {fitting::Parameter::I0, fitting::Parameter::b};
  settings.min_bins = kShippedMinBins;
  settings.fallback = paper;
  return settings;
}

RheologyFitSettings shipped_fit_settings(const fitting::RheologyFile& paper, const ShippedData& data) {
  RheologyFitSettings settings = shipped_fit_settings(paper);
  for (std::size_t r = 0; r < data.later.profiles.size(); ++r) {
    const io::Profiles& later = data.later.profiles[r];
    // a training flow's later state only: a held-out flow's bed stays out of every fit
    const bool of_training = std::any_of(data.training.profiles.begin(), data.training.profiles.end(),
                                         [&](const io::Profiles& t) { return io::same_flow(t.scene, later.scene); });
    if (later.steady_state == io::SteadyState::reached && of_training) {
      settings.creep_profiles.push_back(&later);
      settings.creep_sources.push_back(data.later.paths[r]);
    }
  }
  return settings;
}

}  // namespace granflow::pipeline
