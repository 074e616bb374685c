#include "granflow/dem/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "granflow/io/error.hpp"

namespace granflow::dem {

void append_snapshot(const std::string& path, const Simulation& sim) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "a"), &std::fclose);
  if (!file) throw Error("cannot open snapshot file " + path + " for appending");
  std::FILE* f = file.get();
  const ParticleState& s = sim.particles();
  const BumpyBase& b = sim.base();
  const double Lx = sim.model().length, half_width = 0.5 * sim.model().width;
  double y_lo = -b.radius, y_hi = 1.0;
  for (double y : b.y) y_lo = std::min(y_lo, y - b.radius);
  for (std::size_t i = 0; i < s.size(); ++i) y_hi = std::max(y_hi, s.y[i] + s.radius[i]);
  std::fprintf(f, "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\n", static_cast<long long>(sim.step_count()),
               s.size() + b.size());
  std::fprintf(f, "ITEM: BOX BOUNDS pp ff ff\n0 %.10g\n%.10g %.10g\n%.10g %.10g\n", Lx, y_lo, y_hi, -half_width,
               half_width);
  std::fprintf(f, "ITEM: ATOMS id type x y z radius diameter vx vy vz omegax omegay omegaz\n");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double x = s.x[i] - Lx * std::floor(s.x[i] / Lx);
    std::fprintf(f, "%lld 1 %.9g %.9g %.9g %.6g %.6g %.9g %.9g %.9g %.9g %.9g %.9g\n",
                 static_cast<long long>(s.id[i] + 1), x, s.y[i], s.z[i], s.radius[i], 2.0 * s.radius[i], s.vx[i],
                 s.vy[i], s.vz[i], s.wx[i], s.wy[i], s.wz[i]);
  }
  for (std::size_t k = 0; k < b.size(); ++k)
    std::fprintf(f, "%lld 2 %.9g %.9g %.9g %.6g %.6g 0 0 0 0 0 0\n", static_cast<long long>(s.size() + k + 1), b.x[k],
                 b.y[k], b.z[k], b.radius, 2.0 * b.radius);
  if (std::ferror(f)) throw Error("cannot write snapshot file " + path);
}

}  // namespace granflow::dem
