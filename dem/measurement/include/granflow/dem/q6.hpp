#pragma once
// The in-layer bond-orientational order parameter of the reference paper, in the x–z plane:
//   ψ_j = (1/N_bj) Σ_k exp(6 i θ_jk),
// over the in-layer neighbours k of particle j: |y_k − y_j| < layer_height and in-plane distance
// √(Δx² + Δz²) below the cut-off (the first minimum of the in-layer g(r)), Δx periodic; θ_jk is the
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

// An in-layer bond j–k with e = exp(6iθ_jk) (the same for k–j, since θ_kj = θ_jk + π).
struct InLayerBond {
  std::size_t j, k;
  std::complex<double> e;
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

// The first minimum of g(r) after its first peak (the q6 neighbour cut-off); a three-bin moving
// average smooths the histogram first. Throws if g has no peak followed by a minimum.
double first_minimum(const InLayerPairDistribution& distribution);

}  // namespace granflow::dem
