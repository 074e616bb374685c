#pragma once
// The bumpy base: a fixed slice of a random close packed bed of mono-sized spheres.
//
// Method (a compression / jamming protocol, O'Hern et al. 2003 style): N spheres of diameter d
// at random in a box that is periodic in all three directions, Lx × H × Lz; soft harmonic
// overlap energy U = Σ (kn/2) δ²; the box is compressed along y in steps, the energy minimised
// with FIRE (Bitzek et al. 2006) after each; a step that leaves a residual energy (the packing
// jammed, or relaxes too slowly: within ~0.005 of jamming) is undone and the step halved, down
// to 0.005. Without gravity, without friction and without any wall, this gives a random close
// packing (φ ≈ 0.63, within 0.01 below the jamming point φ_J ≈ 0.64 of monodisperse spheres),
// free of wall-induced layering, with no overlaps. A slice of the requested thickness is cut
// from it and shifted so that the centres lie in −thickness ≤ y ≤ 0; being periodic in x and z,
// it tiles the channel's periodic x and reaches both sidewalls without a gap.
#include <cstdint>
#include <random>
#include <vector>

namespace granflow::dem {

struct BumpyBase {
  std::vector<double> x, y, z;  // centres: x in [0, Lx), z in [−Lz/2, Lz/2), y in [−thickness, 0]
  double radius = 0.5;
  double bed_packing_fraction = 0.0;    // φ of the whole jammed periodic bed the slice was cut from
  double slice_packing_fraction = 0.0;  // sphere volume of the slice's centres / (Lx·thickness·Lz)
  std::size_t size() const { return x.size(); }
};

// Builds the base for a channel of length Lx and width Lz, spheres of diameter d.
BumpyBase make_bumpy_base(double Lx, double Lz, double thickness, double d, std::mt19937_64& rng);

}  // namespace granflow::dem
