#pragma once
// One DEM-vs-continuum validation as validate and demo run it: the profile's own scene predicted
// with the profile's q6 map, compared with the DEM; and its table and JSON forms.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "granflow/continuum/prediction.hpp"
#include "granflow/continuum/validation.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::cli {

struct ValidationRun {
  double wall_friction = 0.0;  // the continuum's μw
  continuum::Prediction prediction;
  continuum::ValidationReport report;
};

// The continuum's wall friction is the rheology file's effective one (fitting/wall_friction.hpp).
ValidationRun validate_profiles(const io::Profiles& profiles, const fitting::RheologyFile& rheology);
nlohmann::json validation_json(const ValidationRun& run);
void print_validation_table(const std::vector<std::pair<std::string, ValidationRun>>& runs);

}  // namespace granflow::cli
