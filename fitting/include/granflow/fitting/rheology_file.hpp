#pragma once
// The rheology JSON file (DESIGN.md "Rheology JSON"):
//   {"disordered": {q6, mu_s, mu_m, I0, phi_max, a, b, stderr{...}, n_points, rms},
//    "ordered": {...}, "interpolation": "linear_q6"}
// stderr, n_points and rms are optional (the paper's Table I has none). A fit also writes, all
// optional: rms_mu, rms_phi (absolute RMS residuals; rms is that of the whitened residuals),
// correlation {parameters: [names], matrix: [[...]]} (null where unavailable), at_bound and
// shared (parameter names). "friction_measure": "invariant" (default, the paper's μ = |τ|/P) or
// "continuum" (friction_measure.hpp) says which μ and I the parameters describe.
#include <vector>
#include <map>
#include <optional>
#include <string>

#include "granflow/fitting/friction_measure.hpp"
#include "granflow/fitting/rheology.hpp"

namespace granflow::fitting {

struct StateFitSummary {
  std::map<std::string, double> standard_error;  // "stderr" in the file, by parameter name
  std::optional<long> n_points;
  std::optional<double> rms;
  std::optional<double> rms_mu, rms_phi;
  std::vector<std::string> correlation_parameters;
  std::vector<std::vector<double>> correlation;  // NaN where unavailable (null in the file)
  std::vector<std::string> at_bound, shared;
};

struct RheologyFile {
  Rheology rheology;
  StateFitSummary disordered_fit, ordered_fit;
  FrictionMeasure measure = FrictionMeasure::invariant;
  std::string source;  // path it was read from, for messages
};

RheologyFile read_rheology_file(const std::string& path);
RheologyFile parse_rheology(const std::string& json_text, const std::string& source);
std::string rheology_to_json(const RheologyFile& file);  // pretty-printed
void write_rheology_file(const std::string& path, const RheologyFile& file);  // atomic

}  // namespace granflow::fitting
