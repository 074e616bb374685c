#pragma once
// Synthetic profiles and fields with the physics' shapes (a Bagnold profile, a wall-ordered q6
// map), for the CLI and figure tests.
#include <cmath>

#include "granflow/io/field_file.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::testing {

// Bagnold u(y) = A [H^{3/2} − (H − y)^{3/2}] with a wall-slowed z dependence, φ = 0.58 − 0.1 I,
// q6 rising towards the walls, and μ(I), I consistent with the paper's disordered rheology.
inline io::Profiles synthetic_profiles(double H = 20.0, double W = 10.0, double wall_friction = 0.1) {
  io::Profiles p;
  p.scene = io::parse_scene("[channel]\nwidth = " + std::to_string(W) + "\nwall_friction = " +
                                std::to_string(wall_friction) + "\n[particles]\ncount = 4000\n",
                            "synthetic.toml");
  const int ny = int(H), nz = int(W);
  p.y = Eigen::VectorXd::LinSpaced(ny, 0.5, H - 0.5);
  p.z = Eigen::VectorXd::LinSpaced(nz, -0.5 * W + 0.5, 0.5 * W - 0.5);
  auto m = [&] { return io::SectionMap(ny, nz); };
  io::SectionMap vx = m(), phi = m(), q6 = m(), I = m(), mu = m(), P = m();
  for (int i = 0; i < ny; ++i) {
    for (int k = 0; k < nz; ++k) {
      double y = p.y[i], z = p.z[k];
      double wall = 1.0 - 0.3 * std::pow(2.0 * z / W, 4);
      vx(i, k) = 0.02 * (std::pow(H, 1.5) - std::pow(H - y, 1.5)) * wall;
      I(i, k) = (0.05 + 0.4 * y / H) * (0.8 + 0.2 * wall);
      q6(i, k) = std::min(0.98, 0.05 + 0.9 * std::pow(2.0 * std::abs(z) / W, 3));
      mu(i, k) = 0.38 + 0.35 * I(i, k) / (I(i, k) + 0.38);
      phi(i, k) = 0.59 - 0.18 * std::pow(I(i, k), 1.18) + 0.08 * q6(i, k);
      P(i, k) = 0.5 * (H - y);
    }
  }
  p.mean = {{"vx", vx}, {"phi", phi}, {"q6", q6}, {"inertial_number", I}, {"mu", mu}, {"pressure", P}};
  for (const auto& [name, map] : p.mean) p.std[name] = 0.02 * map.cwiseAbs();
  p.fine_y = Eigen::VectorXd::LinSpaced(20 * ny, 0.025, H - 0.025);
  p.fine_number_density = io::SectionMap::Constant(20 * ny, nz, 1.1);
  for (int i = 0; i < 20 * ny; ++i) p.fine_number_density.row(i).array() += 0.5 * std::cos(2 * M_PI * p.fine_y[i]);
  p.provenance.version = "synthetic";
  return p;
}

// The "prediction" of the same profile, 5 % faster, on a finer grid.
inline io::Field synthetic_field(const io::Profiles& p, double factor = 1.05) {
  io::Field f;
  f.scene = p.scene;
  const double H = double(p.y.size()), W = p.scene.channel.width;
  const int ny = 2 * int(H), nz = 2 * int(W);
  f.y = Eigen::VectorXd::LinSpaced(ny, 0.25, H - 0.25);
  f.z = Eigen::VectorXd::LinSpaced(nz, -0.5 * W + 0.25, 0.5 * W - 0.25);
  for (const char* name : {"vx", "phi", "pressure", "inertial_number", "mu", "q6"}) f.maps[name] = io::SectionMap(ny, nz);
  for (int i = 0; i < ny; ++i) {
    for (int k = 0; k < nz; ++k) {
      double y = f.y[i], z = f.z[k], wall = 1.0 - 0.3 * std::pow(2.0 * z / W, 4);
      f.maps["vx"](i, k) = factor * 0.02 * (std::pow(H, 1.5) - std::pow(H - y, 1.5)) * wall;
      f.maps["q6"](i, k) = std::min(0.98, 0.05 + 0.9 * std::pow(2.0 * std::abs(z) / W, 3));
      f.maps["phi"](i, k) = 0.56;
      f.maps["pressure"](i, k) = 0.5 * (H - y);
      f.maps["inertial_number"](i, k) = 0.25;
      f.maps["mu"](i, k) = 0.5;
    }
  }
  f.attributes["height"] = H;
  f.attributes["flow_rate"] = 0.0;
  f.notes["outcome"] = "flowing";
  return f;
}

}  // namespace granflow::testing
