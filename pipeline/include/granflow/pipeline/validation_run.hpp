#pragma once
// One DEM-vs-continuum validation as `granflow validate`, the demo and leave-one-out run it: the
// profile's own scene predicted with the profile's q6 map (OrderSource::dem) or with the rheology
// file's order closure from the scene alone (OrderSource::closure), compared with the DEM, with
// the extra solves that say how much of the error is the wall law's (below).
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "granflow/continuum/prediction.hpp"
#include "granflow/continuum/validation.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/pipeline/prediction_band.hpp"

namespace granflow::pipeline {

// Where the validation's q6 map comes from: `validate --q6-source dem|closure`.
enum class OrderSource { dem, closure };
const char* name_of(OrderSource source);
OrderSource order_source_named(const std::string& name);  // throws listing the choices

struct ValidationOptions {
  OrderSource order = OrderSource::dem;
  bool band = false;  // carry the fit's covariance to the flow rate (prediction_band.hpp)
};

struct ValidationRun {
  // The continuum's μw; under the lateral stress wall law the walls' effective Σ τw / Σ P over
  // their sliding rows (NaN where none slides), beside the DEM's own.
  double wall_friction = 0.0;
  double dem_wall_friction = NAN;  // the profile's own τw/P_h on its sliding wall bins (NaN: none)
  // The flow-rate error's standard error from the wall ratio's: ½ |Q(r − σr) − Q(r + σr)| / Q_DEM
  // (NaN when the file has no wall ratio with an error, the walls do not slide, or the scene uses
  // the lateral stress wall law, whose errors the prediction band carries).
  double flow_rate_wall_error = NAN;
  // The DEM flow rate's own standard error over its sets, relative: s(Q_set) / (√n Q̄_set)
  // (NaN with fewer than two sets) — how well the DEM itself knows the number compared with.
  double flow_rate_dem_error = NAN;
  // The flow-rate error with the continuum's μw set to the profile's own (NaN where that is
  // undefined): what the rheology alone misses, the wall law's share taken out.
  double flow_rate_error_own_wall = NAN;
  continuum::Prediction prediction;
  continuum::ValidationReport report;
  // With ValidationOptions::band: the prediction band, σ_Q relative to the continuum's flow rate
  // on the DEM's bins, and whether the DEM's flow rate lies within 2σ of the prediction, σ the
  // band's and the DEM's own set error in quadrature: |Q_c − Q_d| ≤ 2 √(σ_c² + σ_d²).
  std::optional<PredictionBand> band;
  double flow_rate_continuum_std = NAN;
  std::optional<bool> flow_rate_within_2sigma;
  std::string failure;  // the demo's tables: why no steady state was found ("" = a prediction)
};

// The continuum's wall friction is the rheology file's effective one (fitting/wall_friction.hpp).
// The flow rate is steep in μw where the walls carry much of the weight (Q changes 2–3 % per 1 %
// of μw at μpw ≥ 0.1), so the wall ratio's standard error is carried to Q by two more solves.
// OrderSource::closure needs a rheology file with an order closure (an Error naming it otherwise).
ValidationRun validate_profiles(const io::Profiles& profiles, const fitting::RheologyFile& rheology,
                                const std::string& source, const ValidationOptions& options = {});
// The same for a table of many scenes: a scene with no steady state (Error no_solution) is a run
// with its failure set, not the end of the table.
ValidationRun validate_profiles_in_table(const io::Profiles& profiles, const fitting::RheologyFile& rheology,
                                         const std::string& source, const ValidationOptions& options = {});

// A validation of a named profile: the row of a table.
struct NamedValidation {
  std::string name;
  ValidationRun run;
};

// Each profile (sources[i] names profiles[i] in messages; the row name is its file stem).
std::vector<NamedValidation> validate_each(const std::vector<const io::Profiles*>& profiles,
                                           const std::vector<std::string>& sources,
                                           const fitting::RheologyFile& rheology,
                                           const ValidationOptions& options = {});

}  // namespace granflow::pipeline
