#pragma once
// The flowing particles as a structure of arrays: one contiguous array per component, so the
// force loop streams through memory. The arrays are re-sorted in cell order at every neighbour
// rebuild; `id` is each particle's permanent number (insertion order), unchanged by sorting.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granflow::dem {

struct ParticleState {
  std::vector<double> x, y, z;        // centre (x unwrapped between rebuilds, in [0, Lx) after)
  std::vector<double> vx, vy, vz;     // velocity
  std::vector<double> wx, wy, wz;     // angular velocity
  // Velocities predicted at the end of the current step, v + (dt/2) F/m (work arrays of the
  // time step, filled before each force evaluation; not part of the saved state).
  std::vector<double> px, py, pz, qx, qy, qz;
  std::vector<double> fx, fy, fz;     // force of the last step (gravity + contacts)
  std::vector<double> tx, ty, tz;     // torque of the last step
  std::vector<double> radius;         // d/2
  std::vector<double> mass;           // m = ρp π d³/6
  std::vector<double> inv_mass;       // 1/m
  std::vector<double> inv_inertia;    // 1/I, I = m d²/10
  std::vector<std::int64_t> id;       // permanent particle number
  // Tangential history with the sidewalls z = −Lz/2 ("lo") and z = +Lz/2 ("hi"); kept only
  // when the walls are frictional (empty otherwise).
  std::vector<double> wall_lo_shear, wall_hi_shear;  // 3 per particle

  std::size_t size() const { return x.size(); }

  // Appends a particle at rest with diameter d and density rho.
  void add(std::int64_t particle_id, double cx, double cy, double cz, double d, double rho);
  // Reorders every array: new index k holds what was at order[k].
  void permute(const std::vector<std::int32_t>& order);
};

}  // namespace granflow::dem
