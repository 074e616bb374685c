#pragma once
// Exact volume of a sphere inside a cross-section bin. A bin spans the whole periodic length in x,
// so it is the prism y0 < y < y1, z0 < z < z1; a sphere of radius R centred at (yc, zc) puts
//   V = ∫_{y0}^{y1} A(ρ(y)) dy,   ρ(y)² = R² − (y − yc)²,
// into it, where A is the area of the disc of radius ρ between the planes z0 and z1. That area is
// the difference of S(ρ, t), the area of the disc below z = t (relative to the centre):
//   S(ρ, t) = 0 (t ≤ −ρ),  πρ² (t ≥ ρ),  ρ²(π/2 + asin(t/ρ)) + t√(ρ² − t²) otherwise.
// The y integral is done piecewise: exactly where S is a polynomial (πρ² or 0) and by Gauss–Legendre
// after the substitution s = s* sin θ (s* = √(R² − t²)) where it is not, which removes the
// square-root end-point behaviour, so the quadrature converges spectrally.
namespace granflow::dem {

// Volume of the sphere (radius, centre yc, zc) with y0 < y < y1 and z0 < z < z1.
double sphere_bin_volume(double radius, double yc, double zc, double y0, double y1, double z0, double z1);

// Volume of the sphere with y0 < y < y1 (no z limits): π ∫ (R² − s²) ds, exact.
double sphere_slab_volume(double radius, double yc, double y0, double y1);

}  // namespace granflow::dem
