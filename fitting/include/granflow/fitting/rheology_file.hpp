#pragma once
// The rheology JSON file (docs/formats.md "Rheology (JSON)"):
//   {"disordered": {q6, mu_s, mu_m, I0, phi_max, a, b, stderr{...}, n_points, rms},
//    "ordered": {...}, "interpolation": "linear_q6"}
// stderr, n_points and rms are optional (the paper's Table I has none). A fit also writes, all
// optional: rms_mu, rms_phi (absolute RMS residuals; rms is that of the whitened residuals),
// correlation {parameters: [names], matrix: [[...]]} (null where unavailable), at_bound and
// shared (parameter names). "friction_measure": "invariant" (default, the paper's μ = |τ|/P) or
// "continuum" (friction_measure.hpp) says which μ and I the parameters describe. Optional
// "wall_friction_ratio": {value, stderr, n_points, n_contact_points (of them, τw from the wall
// contacts; fitting/wall_friction.hpp)}: the continuum's wall friction is value · μpw
// (wall_friction.hpp); without it, μpw. Optional "order_closure": {form: "wall_nucleation" |
// "stress_ratio", q_disordered, q_wall, length_0, length_per_wall_friction, with stress_ratio also
// q_ordered, stress_ratio_threshold, stress_ratio_width, and from the fit stderr{...},
// covariance [[...]], n_points, rms, scenes} (order_closure.hpp): with it, `predict` without a q6
// map predicts the order field. Optional "nonlocal": {amplitude, and from the fit stderr,
// n_points, effective_points, rms_log_velocity, scenes; with an A per state also
// ordered_amplitude, ordered_stderr and correlation, amplitude being then the disordered A}
// (nonlocal_amplitude.hpp): the A of the nonlocal rheology when the scene sets none. Optional "wall_lateral_stress": {form ("linear_I" | "linear_I_q6"), k0_disordered,
// k1_disordered, k0_ordered, k1_ordered, I_range [min, max], covariance [[...]], n_points, rms,
// sliding_fraction {value, stderr, n_points, n_contact_points}} (lateral_stress_ratio.hpp): the
// wall law of [continuum] wall_law = "lateral_stress", τw = μpw f K*(I, q6) P.
#include <vector>
#include <map>
#include <optional>
#include <string>

#include "granflow/fitting/friction_measure.hpp"
#include "granflow/fitting/nonlocal_amplitude.hpp"
#include "granflow/fitting/order_closure.hpp"
#include "granflow/fitting/rheology.hpp"
#include "granflow/fitting/wall_friction.hpp"
#include "granflow/io/scene.hpp"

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
  std::optional<WallFrictionRatio> wall_friction_ratio;
  std::optional<WallFrictionRatio> wall_sliding_fraction;  // f, with rheology.lateral_stress_ratio
  std::optional<OrderClosure> order_closure;
  OrderClosureFitSummary order_closure_fit;  // meaningful only with order_closure
  std::optional<NonlocalAmplitude> nonlocal_amplitude;
  std::string source;  // path it was read from, for messages
};

// The wall friction the continuum uses for a channel whose particle–wall coefficient is mu_pw:
// c_w μpw under the constant ratio, f μpw under the lateral stress law (whose K* the continuum
// multiplies in at each height); an Error when the file lacks what the law needs.
double continuum_wall_friction(const RheologyFile& file, double mu_pw,
                               io::WallLaw law = io::WallLaw::constant_ratio);
// The scene the continuum solves for a particle scene: its wall friction the continuum's, and its
// nonlocal amplitude the scene's own, else the file's fitted one (nonlocal_amplitude.hpp).
io::Scene continuum_scene(const RheologyFile& file, const io::Scene& particle_scene);

RheologyFile read_rheology_file(const std::string& path);
RheologyFile parse_rheology(const std::string& json_text, const std::string& source);
std::string rheology_to_json(const RheologyFile& file);  // pretty-printed
void write_rheology_file(const std::string& path, const RheologyFile& file);  // atomic

}  // namespace granflow::fitting
