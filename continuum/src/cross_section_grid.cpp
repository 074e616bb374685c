#include "granflow/continuum/cross_section_grid.hpp"

#include "granflow/io/error.hpp"

namespace granflow::continuum {
namespace {

// h̃(η) = (1 + s/2) η − (s/2) η³: h̃(±1) = ±1, spacing 1 − s at η = ±1, monotone for s < 1.
double wall_map(double eta, double s) { return (1.0 + 0.5 * s) * eta - 0.5 * s * eta * eta * eta; }

}  // namespace

CrossSectionGrid make_grid(int ny, int nz, double height, double z_min, double z_max, double stretching,
                           bool stretch_z_min, bool stretch_z_max) {
  if (ny < 1 || nz < 1) throw Error("continuum grid: ny and nz must be at least 1", ErrorKind::bad_input);
  if (!(height > 0.0)) throw Error("continuum grid: the height must be positive", ErrorKind::bad_input);
  if (!(stretching >= 0.0 && stretching < 1.0))
    throw Error("continuum grid: stretching must be in [0, 1)", ErrorKind::bad_input);
  const double s = stretching;
  CrossSectionGrid g;
  g.height = height;
  g.y_faces.resize(ny + 1);
  for (int j = 0; j <= ny; ++j) {
    double xi = static_cast<double>(j) / ny;
    g.y_faces[j] = height * ((1.0 - s) * xi + s * xi * xi);  // y = H·g(ξ)
  }
  g.y_faces[ny] = height;
  g.z_faces.resize(nz + 1);
  const double length = z_max - z_min;
  for (int k = 0; k <= nz; ++k) {
    double xi = static_cast<double>(k) / nz;
    double h;
    if (stretch_z_min && stretch_z_max) {
      h = 0.5 * (1.0 + wall_map(2.0 * xi - 1.0, s));  // both ends are walls
    } else if (stretch_z_max) {
      h = wall_map(xi, s);  // the half η ∈ [0, 1]: uniform-ish at the symmetry plane, fine at the wall
    } else if (stretch_z_min) {
      h = 1.0 - wall_map(1.0 - xi, s);
    } else {
      h = xi;
    }
    g.z_faces[k] = z_min + length * h;
  }
  g.z_faces[0] = z_min;
  g.z_faces[nz] = z_max;
  g.y.resize(ny);
  g.z.resize(nz);
  for (int j = 0; j < ny; ++j) g.y[j] = 0.5 * (g.y_faces[j] + g.y_faces[j + 1]);
  for (int k = 0; k < nz; ++k) g.z[k] = 0.5 * (g.z_faces[k] + g.z_faces[k + 1]);
  return g;
}

}  // namespace granflow::continuum
