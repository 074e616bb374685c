#pragma once
// The rheology JSON file (DESIGN.md "Rheology JSON"):
//   {"disordered": {q6, mu_s, mu_m, I0, phi_max, a, b, stderr{...}, n_points, rms},
//    "ordered": {...}, "interpolation": "linear_q6"}
// stderr, n_points and rms are optional (the paper's Table I has none).
#include <map>
#include <optional>
#include <string>

#include "granflow/fitting/rheology.hpp"

namespace granflow::fitting {

struct StateFitSummary {
  std::map<std::string, double> standard_error;  // "stderr" in the file, by parameter name
  std::optional<long> n_points;
  std::optional<double> rms;
};

struct RheologyFile {
  Rheology rheology;
  StateFitSummary disordered_fit, ordered_fit;
  std::string source;  // path it was read from, for messages
};

RheologyFile read_rheology_file(const std::string& path);
RheologyFile parse_rheology(const std::string& json_text, const std::string& source);
std::string rheology_to_json(const RheologyFile& file);  // pretty-printed
void write_rheology_file(const std::string& path, const RheologyFile& file);  // atomic

}  // namespace granflow::fitting
