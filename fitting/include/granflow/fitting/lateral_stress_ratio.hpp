#pragma once
// The bulk's lateral stress ratio K* = −σzz/P_h as a law of I and q6, the normal stress the
// sidewalls carry (data/wall_check/wall_law.md; docs/physics.md "The sidewalls' normal stress").
//
// In every DEM flow the wall's normal stress is the lateral stress σzz of the whole row (σzz of
// the wall column over that of the bulk at the same height is 0.98–1.01), so it is a property of
// the bulk, like μ(I) and φ(I), and is fitted the same way: on the flowing bulk bins, each state a
// straight line in the continuum's I, the states interpolated in q6 by the rheology's own weight
// w(q6) = (q6 − q̄6,dis)/(q̄6,ord − q̄6,dis):
//
//   K*(I, q6) = (1 − w) (k0_d + k1_d I) + w (k0_o + k1_o I)            (form linear_I_q6),
//
// or one line for both states, K*(I) = k0 + k1 I (form linear_I: k0_d = k0_o, k1_d = k1_o). The
// shipped scenes prefer the second out of sample (docs/findings.md "The sidewalls' normal stress"):
// the partly ordered sheared layers have K* ≈ 0.45–0.5 and the crystal 1.2–1.35, so a line per
// state interpolated in q6 has an ordered line falling steeply with I that the ordered flows do
// not follow.
//
// The bins: every bin of a profiles file whose centre is at least 2 d from both sidewalls (the
// wall's own columns carry the wall gap), with finite σzz, φ, q6 and I_c ≥ I_floor, more than
// 1 d above the base and below its column's free surface (the rheology fit's rules,
// bin_selection.hpp). K* = −σzz/P_h, I = I_c (friction_measure.hpp).
//
// The law is linear in θ = (k0_d, k1_d, k0_o, k1_o) (or (k0, k1)): weighted least squares, each bin weighted by
// its pooled variance (pooled_variance.hpp) from the std of σzz over the sets, s_K = s_σzz/P_h.
// With the whitened design matrix J (rows x_i/s̃_i, x_i = ((1 − w), (1 − w) I, w, w I)) the
// estimate solves min ‖J θ − K/s̃‖², and its covariance is (JᵀJ)⁻¹ χ²_ν, χ²_ν the whitened
// residuals' mean square over ν = n − 4 (the spread the data show, not the one the stds claim).
//
// The law is a straight line only over the I it was fitted on: it is evaluated at I clamped to
// that range, [I_min, I_max] of the bins.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "granflow/io/profiles_file.hpp"

namespace granflow::fitting {

enum class LateralStressForm { linear_I, linear_I_q6 };  // "linear_I", "linear_I_q6"
const char* name_of(LateralStressForm form);
LateralStressForm lateral_stress_form_named(const std::string& name);  // an Error lists the spellings

struct LateralStressRatio {
  LateralStressForm form = LateralStressForm::linear_I_q6;
  // θ = (k0_d, k1_d, k0_o, k1_o); with linear_I the two states' lines are the same
  std::array<double, 4> k{};
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();  // NaN when the fit could not give one
  double I_min = 0.0, I_max = 0.0;                      // the fitted range of I
  std::size_t n_bins = 0;
  double rms = 0.0;  // of the residuals K* − K*(I, q6)

  // K*(I, w) with the order weight w of the rheology (Rheology::order_weight), I clamped to the range.
  double at(double I, double weight) const;
};

// Every parameter's name in the file, in the order of k.
constexpr std::array<const char*, 4> kLateralStressParameters = {"k0_disordered", "k1_disordered", "k0_ordered",
                                                                  "k1_ordered"};

struct LateralStressBins {
  std::vector<double> I, q6, ratio, ratio_std;
  std::vector<std::string> source;  // the input of each bin (variances are pooled within one input)
  // The bulk bins of one profiles file; needs phi, vx, q6, shear_rate, stress_xy, stress_xz and
  // stress_zz with their /std (an Error names the missing one). A file with no bulk bin adds none.
  void add(const io::Profiles& profiles, const std::string& source);
  std::size_t size() const { return ratio.size(); }
};

// The law fitted to the bins at the rheology's q̄6 of the two states; an Error when there are
// fewer than 8 bins or the bins cannot separate the parameters (e.g. one state only with
// linear_I_q6). With linear_I the covariance is that of (k0, k1) spread over both states' entries.
LateralStressRatio fit_lateral_stress_ratio(const LateralStressBins& bins, double q6_disordered, double q6_ordered,
                                            LateralStressForm form = LateralStressForm::linear_I_q6);

}  // namespace granflow::fitting
