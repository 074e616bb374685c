#pragma once
// The paper's model check (its Fig. 5): with the fitted q6-weighted rheology, predict μ and φ of
// every flowing bin, partially ordered ones included, and measure how many lie within ±tolerance
// (relative) of the measured values; the paper finds ±10 % for all its data.
#include <cstddef>
#include <string>
#include <vector>

#include "granflow/fitting/fit_data.hpp"
#include "granflow/fitting/rheology.hpp"

namespace granflow::fitting {

struct BinPrediction {
  std::string origin;
  double I, q6;
  double mu, mu_th, phi, phi_th;
  double mu_error, phi_error;  // relative: (μ_th − μ)/μ, (φ_th − φ)/φ
  double worst() const;        // max(|mu_error|, |phi_error|)
};

struct ModelCheck {
  double tolerance = 0.1;
  std::size_t n_bins = 0;
  double mu_within = 0.0;    // fraction of bins with |μ_th − μ| ≤ tolerance μ
  double phi_within = 0.0;   // fraction with |φ_th − φ| ≤ tolerance φ
  double both_within = 0.0;  // fraction with both
  std::vector<BinPrediction> worst;  // the bins with the largest worst(), largest first
};

// Throws an Error if bins is empty.
ModelCheck check_model(const Rheology& rheology, const FitData& bins, double tolerance = 0.1,
                       std::size_t n_worst = 5);

}  // namespace granflow::fitting
