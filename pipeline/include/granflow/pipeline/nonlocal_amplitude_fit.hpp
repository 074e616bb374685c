#pragma once
// The nonlocal amplitude A (fitting/nonlocal_amplitude.hpp) fitted with Ceres to the creeping
// beds of DEM profiles.
//
// Each profile's own scene is predicted with the nonlocal rheology — its DEM q6 map, the rheology
// file's laws and wall ratio, A the one free parameter — and compared in its creeping tail: the
// bins inside the material (φ ≥ 0.3) that are not flowing (v_d below 2 % of the largest DEM
// velocity, continuum/validation.hpp), within 6 d below the DEM's fixed-bed top y_b (its centre
// line; a profile whose bed is thinner than 2 d, the tail's first depth, has no tail: its slow
// bins are the base's shear layer), and whose velocity the DEM resolves
// (v_d ≥ 2 s_d/√n_sets, s_d the standard deviation over the n_sets averaging sets):
//
//   r_b(A) = ln(v_c(b; A) / v_d(b))      (v_c bilinear at the bin centre, floored at 10⁻¹² of its
//                                         largest value where the bed is still)
//   A = argmin Σ_b r_b²,   fitted as ln A (A > 0 without a bound, and ξ's natural scale)
//
// The window is where the creep is the flowing layer's spread over ξ, and what the tail's
// validation measures (continuum/validation.hpp, vx at 2, 4, 6 d below y_b). Deeper, the shipped
// μpw = 0.15 bed still creeps at 10⁻⁴–10⁻³ of the surface speed but with a decay length that grows
// with depth (≈ 2 d from y_b to y_b − 8 d, ≈ 3 d below), which no screening of the flowing layer's
// fluidity has (ξ shrinks with depth as μ falls below μs); fitted there, A doubles (0.99 against
// 0.5) and the tail within 6 d comes out 2.5–4 times too fast.
// Unweighted: the measure of a creeping tail is its factor, and the DEM's error of ln v_d in a
// resolved bin (≤ 0.5) is below the model's. The local laws stay as fitted: A moves only the creep
// under them (A → 0 returns the local flow, nonlocal_fluidity.hpp). dr/d ln A is a central difference
// with step 10⁻² in ln A (the fixed point between flow and fluidity settles to 10⁻⁶, so a smaller
// step would difference that noise). Each scene's local steady state is solved once
// (continuum::NonlocalPredictions); an evaluation is one relaxation to the nonlocal state.
//
// With the linear_q6 form (fitting/nonlocal_amplitude.hpp) the parameters are ln A_d and ln A_o,
// each bin's creep then coming from A interpolated in the q6 of the scene's map; the derivatives
// are central differences in each, one-sided where one side has no steady state or leaves A's
// range (a fit at the end of the range).
//
// Standard error: the residuals of one column follow one exponential tail, so neighbouring bins
// are correlated; with ρ the lag-1 correlation of residuals of vertically adjacent creeping bins
// (0 if negative) the bins count as n_eff = n (1 − ρ)/(1 + ρ) independent ones (AR(1)):
//   cov(ln A) = s² (Jᵀ J)⁻¹ · n / n_eff,   s² = Σ r² / (n − m),   J = ∂r/∂ln A,   σ_A = A σ_lnA,
// m the number of amplitudes.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "granflow/fitting/nonlocal_amplitude.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::pipeline {

// A profile takes part with at least this many creeping bins (a tail of a few diameters across
// the width).
inline constexpr std::size_t kMinCreepingBins = 10;
inline constexpr double kTailWindow = 6.0;     // in d below the fixed-bed top
inline constexpr double kMinBedThickness = 2.0;  // in d: a thinner bed has no tail

// The creeping bins of a profile (row i, column k of its bin grid), row by row.
struct CreepingBin {
  Eigen::Index i = 0, k = 0;
};
std::vector<CreepingBin> creeping_bins(const io::Profiles& profiles);

struct NonlocalAmplitudeFit {
  fitting::NonlocalAmplitude amplitude;
  std::vector<double> scene_rms;  // RMS of r_b per fitted profile, in amplitude.scenes' order
  double correlation = 0.0;       // ρ
  int evaluations = 0;            // nonlocal relaxations
};

// Which fluidity equation A is fitted with (recorded in the result), and whether A is one value or
// one per state.
struct NonlocalFitForm {
  io::NonlocalForm form = io::NonlocalForm::steady;
  io::FluidityBase base = io::FluidityBase::zero_flux;
  fitting::AmplitudeOrderForm amplitude = fitting::AmplitudeOrderForm::uniform;
};

// The fit over the profiles with enough creeping bins (sources name them; their stems become
// amplitude.scenes); nullopt when none has. progress (may be empty) hears each evaluation.
std::optional<NonlocalAmplitudeFit> fit_nonlocal_amplitude(const std::vector<const io::Profiles*>& profiles,
                                                           const std::vector<std::string>& sources,
                                                           const fitting::RheologyFile& rheology,
                                                           const NonlocalFitForm& form = {},
                                                           const std::function<void(const std::string&)>& progress = {});

}  // namespace granflow::pipeline
