#pragma once
// One sample of a granular flow as the measurements see it: the flowing particles and every
// active contact, in plain arrays. The native engine fills it at each sampling time; a reader of
// another engine's dumps (LAMMPS) fills the same struct, so the coarse graining does not care
// which engine made the particles.
#include <cstddef>
#include <vector>

namespace granflow::dem {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

// A contact seen from particle i: the force on i and the branch vector r = x_i − x_partner,
// where x_partner is the partner's centre (particle or base particle) or the contact point (wall).
// With f the force on i this sign makes σ = −(1/V) Σ f ⊗ r negative in compression.
struct ContactRecord {
  Vec3 force;        // on particle i
  Vec3 branch;       // x_i − x_partner
  Vec3 centre;       // x_i (the branch segment runs from centre − branch to centre)
  bool both_flowing; // partner is a flowing particle: the pair is listed once, not twice
  bool wall = false; // partner is a sidewall (the branch runs from the contact point on it)
};

struct MeasurementFrame {
  double time = 0.0;
  double length = 0.0;  // periodic length Lx (for in-layer neighbours across the boundary)
  double width = 0.0;   // sidewalls at z = ±width/2
  std::vector<Vec3> position, velocity;
  std::vector<double> diameter, mass;
  std::vector<ContactRecord> contacts;

  std::size_t size() const { return position.size(); }
};

}  // namespace granflow::dem
