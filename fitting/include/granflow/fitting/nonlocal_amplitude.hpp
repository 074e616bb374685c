#pragma once
// The amplitude A of the nonlocal fluidity's cooperative length ξ = A d/√|μ − μs|
// (continuum/nonlocal_fluidity.hpp, docs/physics.md "Nonlocal fluidity"): the one parameter the
// nonlocal rheology adds to the local laws, fitted to the DEM's creeping beds
// (pipeline/nonlocal_amplitude_fit.hpp) and kept in the rheology file's "nonlocal" section.
//
// A may depend on the order like the local laws' parameters (docs/physics.md "Nonlocal fluidity"):
// fitted as one A per state, A_d and A_o, a point of order q6 takes
//   A(q6) = A_d + w (A_o − A_d),   w = clamp((q6 − q̄6,dis)/(q̄6,ord − q̄6,dis), 0, 1),
// the rheology's order weight (fitting/rheology.hpp) held to [0, 1] so that A stays between the
// two fitted values and ξ positive. Without A_o, A is uniform.
//
// The A a prediction uses, first that present: the scene's [continuum] nonlocal_amplitude and
// nonlocal_amplitude_ordered (the ordered one only with the other, io/scene.hpp; absent, A is
// uniform); the rheology file's fitted values, which belong to the form and base condition they
// were fitted with (a scene asking for another is refused: fitting/rheology_file.hpp
// continuum_scene); the published calibration for glass beads, A = 0.48 (Henann & Kamrin 2013,
// PNAS 110, 6730).
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "granflow/io/scene.hpp"

namespace granflow::fitting {

inline constexpr double kGlassBeadAmplitude = 0.48;

// How A depends on the order: one value, or one per state interpolated in q6 (above).
enum class AmplitudeOrderForm { uniform, linear_q6 };

struct NonlocalAmplitude {
  double value = kGlassBeadAmplitude;  // A, or A_d of the disordered state when ordered is set
  std::optional<double> ordered;       // A_o
  io::NonlocalForm form = io::NonlocalForm::steady;     // the fluidity equation it was fitted with
  io::FluidityBase base = io::FluidityBase::zero_flux;  // and its base condition
  // From the fit: the standard error (residual scatter with the effective number of bins, see the
  // fit), the creeping bins fitted and their effective number, the RMS of ln(v_c/v_DEM) over them,
  // and the profiles (file stems).
  double standard_error = NAN;
  double ordered_standard_error = NAN;
  double correlation = NAN;  // of the estimates of ln A_d and ln A_o
  long n_points = 0;
  double effective_points = 0.0;
  double rms_log_velocity = 0.0;
  std::vector<std::string> scenes;
};

const char* name_of(AmplitudeOrderForm form);
AmplitudeOrderForm amplitude_order_form_named(const std::string& name);  // throws Error(bad_input)

}  // namespace granflow::fitting
