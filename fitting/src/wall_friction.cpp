#include "granflow/fitting/wall_friction.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "granflow/fitting/friction_measure.hpp"
#include "granflow/fitting/profile_data.hpp"
#include "granflow/io/error.hpp"

namespace granflow::fitting {
namespace {
constexpr double kMinWallFriction = 0.01, kMaterial = 0.3, kSlidingFraction = 0.05, kEdgeExclusion = 1.0;
}

void WallBins::add(const io::Profiles& p, const std::string& source) {
  const double mu_pw = p.scene.channel.wall_friction;
  const Eigen::Index ny = Eigen::Index(p.ny()), nz = Eigen::Index(p.nz());
  if (mu_pw < kMinWallFriction || nz < 2) return;
  const auto traction = p.wall_mean.find("shear_stress");
  const bool contacts = traction != p.wall_mean.end();
  for (const char* name : {"phi", "vx", "stress_xz"})
    if (!p.mean.count(name) && !(contacts && std::string(name) == "stress_xz"))
      throw Error(source + ": has no /mean/" + std::string(name) +
                  "; the wall friction needs phi, vx and the wall tractions or stress_xz");
  const io::SectionMap& phi = p.mean.at("phi");
  const io::SectionMap& vx = p.mean.at("vx");
  const double dy = ny > 1 ? p.y[1] - p.y[0] : p.scene.measure.bin_dy;
  const io::SectionMap P_h = hydrostatic_pressure(p);
  const double v_max = vx.unaryExpr([](double v) { return std::isfinite(v) ? v : 0.0; }).maxCoeff();
  for (auto [wall, next, side] : {std::tuple<Eigen::Index, Eigen::Index, Eigen::Index>{0, 1, 0}, {nz - 1, nz - 2, 1}}) {
    const double H = free_surface_height(p.y, phi.col(wall), dy);
    for (Eigen::Index i = 0; i < ny; ++i) {
      if (!(phi(i, wall) >= kMaterial) || !(vx(i, wall) >= kSlidingFraction * v_max)) continue;
      if (p.y[i] < kEdgeExclusion || H - p.y[i] < kEdgeExclusion) continue;
      const double tau = contacts ? traction->second(i, side)
                                  : 1.5 * p.mean.at("stress_xz")(i, wall) - 0.5 * p.mean.at("stress_xz")(i, next);
      if (!std::isfinite(tau)) continue;
      wall_stress.push_back(std::abs(tau));
      coulomb_stress.push_back(mu_pw * P_h(i, wall));
      from_contacts.push_back(contacts);
    }
  }
}

WallFrictionRatio wall_friction_ratio(const WallBins& bins) {
  WallFrictionRatio r;
  r.n_bins = bins.wall_stress.size();
  r.n_contact_bins = std::size_t(std::count(bins.from_contacts.begin(), bins.from_contacts.end(), true));
  if (r.n_bins == 0) return r;
  double tau = 0.0, coulomb = 0.0, sum = 0.0, sum2 = 0.0;
  for (std::size_t b = 0; b < r.n_bins; ++b) {
    tau += bins.wall_stress[b], coulomb += bins.coulomb_stress[b];
    const double ratio = bins.wall_stress[b] / bins.coulomb_stress[b];
    sum += ratio, sum2 += ratio * ratio;
  }
  r.value = tau / coulomb;
  const double n = double(r.n_bins);
  r.standard_error = n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1.0)) / n) : NAN;
  return r;
}

}  // namespace granflow::fitting
