#pragma once
// The in-layer bond-orientational order parameter of the reference paper, in the x–z plane:
//   ψ_j = (1/N_bj) Σ_k exp(6 i θ_jk),
// over the in-layer neighbours k of particle j: |y_k − y_j| < layer_height and in-plane distance
// √(Δx² + Δz²) below the cut-off (the trough of the in-layer g(r), first_minimum), Δx periodic; θ_jk is the
// bond's angle to the x axis. A particle without in-layer neighbours has no ψ. A hexagonal layer
// with rows along x gives ψ = 1 exactly; a square layer gives 0.
#include <complex>
#include <optional>
#include <vector>

#include "granflow/dem/measurement_frame.hpp"

namespace granflow::dem {

struct InLayerNeighbourRule {
  double cutoff = 1.4;        // in-plane distance
  double layer_height = 0.1;  // |Δy| below this
};

// An in-layer bond j–k with e = exp(6iθ_jk) and e2 = exp(2iθ_jk) (the same for k–j, since
// θ_kj = θ_jk + π).
struct InLayerBond {
  std::size_t j, k;
  std::complex<double> e, e2;
};
std::vector<InLayerBond> in_layer_bonds(const MeasurementFrame& frame, const InLayerNeighbourRule& rule);

// ψ_j for every particle of the frame (std::nullopt where it has no in-layer neighbour).
std::vector<std::optional<std::complex<double>>> bond_order_psi6(const MeasurementFrame& frame,
                                                                 const InLayerNeighbourRule& rule);

// The in-layer pair distribution g(r) of the in-plane distance, for r in (0, r_max) in bins of dr,
// normalised by the ideal-gas count of a layer of the same areal density.
struct InLayerPairDistribution {
  std::vector<double> r, g;
};
InLayerPairDistribution in_layer_pair_distribution(const MeasurementFrame& frame, double layer_height,
                                                   double r_max = 2.5, double dr = 0.02);

// The q6 cut-off from g(r): over the window [1.15 d, 1.6 d], g(r) smoothed by a moving average
// over ±0.05 d, S(r), and the depth-weighted centre of the part of S below its window mean,
//   r_c = Σ r_i w_i / Σ w_i,  w_i = max(0, S̄ − S(r_i)).
// The window lies between the contact peak at d and the second shell (√3 d in a hexagonal
// layer); g(r) there is a broad, shallow trough, whose first local minimum in a single frame is
// a noise dip anywhere down its inner flank. Throws if nothing below the window stands above the
// trough (no neighbour shell).
inline constexpr double kCutoffWindow[2] = {1.15, 1.6};
inline constexpr double kCutoffSmoothing = 0.05;
double first_minimum(const InLayerPairDistribution& distribution, double diameter = 1.0);

}  // namespace granflow::dem
