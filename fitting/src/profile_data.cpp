#include "granflow/fitting/profile_data.hpp"

#include <cmath>
#include <cstdio>

#include "granflow/io/error.hpp"

namespace granflow::fitting {
namespace {

struct ProfileField {
  const char* name;  // in /mean and /std
  double FitBin::*mean;
  std::optional<double> FitBin::*spread;  // the std the fit weighs by, for μ and φ
};
constexpr ProfileField kFields[] = {{"inertial_number", &FitBin::I, nullptr},
                                    {"mu", &FitBin::mu, &FitBin::mu_std},
                                    {"phi", &FitBin::phi, &FitBin::phi_std},
                                    {"q6", &FitBin::q6, nullptr}};

std::string bin_name(const std::string& source, std::size_t iy, std::size_t iz, double y, double z) {
  char text[96];
  std::snprintf(text, sizeof text, " bin [%zu][%zu] (y = %g, z = %g)", iy, iz, y, z);
  return source + text;
}

}  // namespace

double free_surface_height(const Eigen::VectorXd& y, const Eigen::VectorXd& phi, double bin_dy) {
  const Eigen::Index n = y.size();
  double largest = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::isfinite(phi[i]) && phi[i] > largest) largest = phi[i];
  if (largest <= 0.0) return 0.0;
  const double half = 0.5 * largest;
  auto value = [&](Eigen::Index i) { return std::isfinite(phi[i]) ? phi[i] : 0.0; };  // empty bins hold no grains
  if (value(n - 1) >= half) return y[n - 1] + 0.5 * bin_dy;
  for (Eigen::Index i = n - 2; i >= 0; --i) {
    if (value(i) >= half) {
      // Linear between the centres i and i + 1: φ(y_H) = ½ max φ.
      double t = (value(i) - half) / (value(i) - value(i + 1));
      return y[i] + t * (y[i + 1] - y[i]);
    }
  }
  return 0.0;  // not reached: the largest value is ≥ half
}

FitData profile_bins(const io::Profiles& profiles, const std::string& source, FrictionMeasure measure) {
  for (const ProfileField& f : kFields) {
    if (!profiles.mean.count(f.name) || !profiles.std.count(f.name)) {
      throw Error(source + ": has no /mean/" + std::string(f.name) + " and /std/" + f.name +
                  (std::string(f.name) == "q6" ? "; the fit needs the order parameter q6 to tell ordered from disordered bins"
                                               : "; the fit needs I, mu, phi and q6"));
    }
  }
  const std::size_t ny = profiles.ny(), nz = profiles.nz();
  const double bin_dy = ny > 1 ? profiles.y[1] - profiles.y[0] : profiles.scene.measure.bin_dy;
  const io::SectionMap& phi = profiles.mean.at("phi");
  std::optional<ContinuumMeasure> continuum;
  if (measure == FrictionMeasure::continuum) continuum = continuum_measure(profiles, source);
  FitData bins;
  bins.reserve(ny * nz);
  const SharedText input(source);
  for (std::size_t iz = 0; iz < nz; ++iz) {
    const double H = free_surface_height(profiles.y, phi.col(static_cast<Eigen::Index>(iz)), bin_dy);
    for (std::size_t iy = 0; iy < ny; ++iy) {
      const auto r = static_cast<Eigen::Index>(iy), c = static_cast<Eigen::Index>(iz);
      FitBin bin;
      bin.origin = bin_name(source, iy, iz, profiles.y[r], profiles.z[c]);
      bin.source = input;
      for (const ProfileField& f : kFields) {
        bin.*f.mean = profiles.mean.at(f.name)(r, c);
        const double spread = profiles.std.at(f.name)(r, c);
        if (f.spread) bin.*f.spread = spread;
        const bool is_I = f.mean == &FitBin::I;  // I < 0 is a bin that is not flowing, not an error
        if (!is_I && bin.*f.mean < 0.0)
          throw Error(bin.origin.str() + ": /mean/" + f.name + " = " + std::to_string(bin.*f.mean) + " is negative");
        if (spread < 0.0) throw Error(bin.origin.str() + ": /std/" + f.name + " = " + std::to_string(spread) + " is negative");
      }
      if (continuum) bin.I = continuum->I(r, c), bin.mu = continuum->mu(r, c), bin.mu_std = continuum->mu_std(r, c);
      bin.height = profiles.y[r];  // the base is y = 0 (docs/physics.md "Walls and base")
      bin.depth = H - profiles.y[r];
      bin.wall_distance = 0.5 * profiles.scene.channel.width - std::abs(profiles.z[c]);  // walls at z = ±W/2
      bins.push_back(std::move(bin));
    }
  }
  return bins;
}

FitData read_profile_data(const std::string& path, FrictionMeasure measure) {
  return profile_bins(io::read_profiles(path), path, measure);
}

}  // namespace granflow::fitting
