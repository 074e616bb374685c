#include "granflow/dem/particle_state.hpp"

namespace granflow::dem {
namespace {

template <class T>
void permute_array(std::vector<T>& a, const std::vector<std::int32_t>& order, std::size_t stride,
                   std::vector<T>& scratch) {
  if (a.empty()) return;
  scratch.resize(a.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t c = 0; c < stride; ++c)
      scratch[k * stride + c] = a[static_cast<std::size_t>(order[k]) * stride + c];
  a.swap(scratch);
}

}  // namespace

void ParticleState::add(std::int64_t particle_id, double cx, double cy, double cz, double d, double rho) {
  constexpr double pi = 3.14159265358979323846;
  const double m = rho * pi * d * d * d / 6.0;
  x.push_back(cx), y.push_back(cy), z.push_back(cz);
  vx.push_back(0.0), vy.push_back(0.0), vz.push_back(0.0);
  wx.push_back(0.0), wy.push_back(0.0), wz.push_back(0.0);
  fx.push_back(0.0), fy.push_back(0.0), fz.push_back(0.0);
  px.push_back(0.0), py.push_back(0.0), pz.push_back(0.0);
  qx.push_back(0.0), qy.push_back(0.0), qz.push_back(0.0);
  tx.push_back(0.0), ty.push_back(0.0), tz.push_back(0.0);
  radius.push_back(0.5 * d);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(10.0 / (m * d * d));  // I = m d²/10 (solid sphere, 2/5 m r²)
  id.push_back(particle_id);
}

void ParticleState::permute(const std::vector<std::int32_t>& order) {
  std::vector<double> scratch;
  for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &px, &py, &pz, &qx, &qy, &qz, &fx, &fy, &fz, &tx,
                  &ty, &tz, &radius, &mass, &inv_mass, &inv_inertia})
    permute_array(*a, order, 1, scratch);
  permute_array(wall_lo_shear, order, 3, scratch);
  permute_array(wall_hi_shear, order, 3, scratch);
  std::vector<std::int64_t> id_scratch;
  permute_array(id, order, 1, id_scratch);
}

}  // namespace granflow::dem
