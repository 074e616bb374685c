#pragma once
// The shipped data set of a data folder: the training profiles `profiles/*.h5` (the rheology is
// fitted to their steady ones), the held-out profiles `profiles/validation/*.h5` (in no fit), and
// `profiles/later/*.h5`, later steady states of those flows (not scenes of their own: a flow is
// one scene in leave-one-scene-out; their rheology is in no fit, their creeping beds calibrate the
// nonlocal amplitude in place of the earlier states' beds of the same flows).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/pipeline/rheology_from_data.hpp"

namespace granflow::pipeline {

// Profiles files read from one folder, in file-name order.
struct ProfilesSet {
  std::vector<io::Profiles> profiles;
  std::vector<std::string> paths;
  std::vector<const io::Profiles*> pointers() const;
};

// `steady` points into `training` and `held_out`: moved, never copied.
struct ShippedData {
  ShippedData() = default;
  ShippedData(ShippedData&&) = default;
  ShippedData(const ShippedData&) = delete;
  ShippedData& operator=(const ShippedData&) = delete;

  ProfilesSet training, held_out, later;
  // The steady profiles of the training and held-out sets, training first: what leave-one-out runs over.
  std::vector<const io::Profiles*> steady;
  std::vector<std::string> steady_paths;
};

// Copies of the profiles, each scene changed by `change` (e.g. another rheology or wall law for
// the same data), with the same paths.
ProfilesSet with_scene_change(const std::vector<const io::Profiles*>& profiles, const std::vector<std::string>& paths,
                              const std::function<void(io::Scene&)>& change);

// The .h5 files directly in folder (none if it does not exist).
ProfilesSet read_profiles_in(const std::filesystem::path& folder);
// Throws granflow::Error when the folder has no training profiles.
ShippedData read_shipped_data(const std::filesystem::path& data_folder);

// The rules the demo and the leave-one-scene-out test fit the shipped data with: a state is
// fitted only with enough bins to determine its six parameters from more than noise, else it
// takes the paper's Table I values (`paper`); I0 and b shared (Table I has them equal).
inline constexpr std::size_t kShippedMinBins = 20;
RheologyFitSettings shipped_fit_settings(const fitting::RheologyFile& paper);
// The same with the steady later states of `data`'s training flows as the nonlocal amplitude's
// extra beds (each flow's latest bed calibrates A; `data` must outlive the settings).
RheologyFitSettings shipped_fit_settings(const fitting::RheologyFile& paper, const ShippedData& data);

}  // namespace granflow::pipeline
