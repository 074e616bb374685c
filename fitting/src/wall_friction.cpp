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
  const auto traction = p.wall_mean.find("shear_stress"), normal = p.wall_mean.find("normal_stress");
  const bool contacts = traction != p.wall_mean.end(), normal_contacts = normal != p.wall_mean.end();
  for (const char* name : {"phi", "vx", "stress_xz"})
    if (!p.mean.count(name) && !(contacts && std::string(name) == "stress_xz"))
      throw Error(source + ": has no /mean/" + std::string(name) +
                  "; the wall friction needs phi, vx and the wall tractions or stress_xz");
  const bool has_sigma_zz = p.mean.count("stress_zz") > 0;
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
      // σw: NaN where the file has neither the normal tractions nor σzz (the bin then counts for c_w only)
      const double sigma_w = normal_contacts ? std::abs(normal->second(i, side))
                             : has_sigma_zz  ? -p.mean.at("stress_zz")(i, wall)
                                             : NAN;
      if (!std::isfinite(tau)) continue;
      wall_stress.push_back(std::abs(tau));
      coulomb_stress.push_back(mu_pw * P_h(i, wall));
      normal_coulomb_stress.push_back(mu_pw * sigma_w);
      from_contacts.push_back(contacts);
    }
  }
}

namespace {

// Σ|τw| / Σ reference over the bins with a positive reference, with the scatter of the per-bin
// ratios over √n.
WallFrictionRatio stress_ratio(const WallBins& bins, const std::vector<double>& reference) {
  WallFrictionRatio r;
  double tau = 0.0, coulomb = 0.0, sum = 0.0, sum2 = 0.0;
  for (std::size_t b = 0; b < bins.wall_stress.size(); ++b) {
    if (!(reference[b] > 0.0)) continue;
    ++r.n_bins;
    r.n_contact_bins += bins.from_contacts[b];
    tau += bins.wall_stress[b], coulomb += reference[b];
    const double ratio = bins.wall_stress[b] / reference[b];
    sum += ratio, sum2 += ratio * ratio;
  }
  if (r.n_bins == 0) return r;
  r.value = tau / coulomb;
  const double n = double(r.n_bins);
  r.standard_error = n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1.0)) / n) : NAN;
  return r;
}

}  // namespace

WallFrictionRatio wall_friction_ratio(const WallBins& bins) { return stress_ratio(bins, bins.coulomb_stress); }

WallFrictionRatio wall_sliding_fraction(const WallBins& bins) { return stress_ratio(bins, bins.normal_coulomb_stress); }

}  // namespace granflow::fitting
