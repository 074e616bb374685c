#pragma once
// Crystalline order in three dimensions, whatever the crystal's orientation: the averaged local
// bond-orientational order of Lechner & Dellago (J. Chem. Phys. 129, 114707, 2008), built on
// Steinhardt, Nelson & Ronchetti's q6. For particle j with the N_j neighbours k at 3D distance
// |r_jk| < cutoff (Δx periodic):
//   q_6m(j)  = (1/N_j) Σ_k Y_6m(r̂_jk),                         m = −6 … 6,
//   q̄_6m(j)  = (q_6m(j) + Σ_k q_6m(k)) / (1 + N_j),              (over j and its neighbours)
//   q̄6(j)    = √( 4π/13 Σ_m |q̄_6m(j)|² ).
// A perfect FCC crystal gives 0.5745 in any orientation, BCC (8 neighbours) 0.6285, simple cubic
// 0.3536; a dense liquid or random packing ≈ 0.2 (the average over the neighbours removes most of
// the 1/√N_j noise of q6(j) itself). Where the in-layer q6 (q6.hpp) sees only the bonds within
// ±0.1 d of a particle's height, this sees every bond, so a crystal whose close-packed planes are
// not parallel to the base (the FCC with its (110) planes on the base and its close-packed rows
// along the flow that the ordered channel flows form) reads as the crystal it is, and strings or a
// one-sided wall layer do not. A particle beside a flat wall has neighbours on one side only and
// reads higher than in the bulk, as in any bond-order parameter.
#include <optional>
#include <vector>

#include "granflow/dem/measurement_frame.hpp"

namespace granflow::dem {

// The 3D neighbour cut-off in diameters: the first minimum of the 3D g(r) of the ordered channel
// flows (its smoothed minimum at 1.29–1.35 d in five of six samples of the fixed bed and the
// ordered layer in three μpw = 0.15 snapshot frames, 1.45 d in the sixth),
// between the first shell at d and the second (√2 d in FCC): it holds the 12 neighbours of FCC.
inline constexpr double kCrystallineCutoff = 1.3;

// q̄6(j) for every particle of the frame (std::nullopt where it has no neighbour).
std::vector<std::optional<double>> averaged_bond_order_q6(const MeasurementFrame& frame,
                                                          double cutoff = kCrystallineCutoff);

}  // namespace granflow::dem
