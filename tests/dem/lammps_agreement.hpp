#pragma once
// Both engines on one small scene from the same initial state (Simulation::channel: the same base,
// particles, diameters and velocities; LAMMPS gets them as its data file), the same schedule (the
// transient is exactly settle_time: max_steady_wait = 0), compared bin by bin for φ and vx.
//
// The statistic. Each engine gives per bin a mean m and a standard deviation s over its n sets.
// If the engines sample the same flow, z = |m_a − m_b| / √(s_a²/n + s_b²/n) follows Welch's t
// distribution with ν = (a + b)² / (a²/(n−1) + b²/(n−1)) degrees of freedom, a = s_a²/n, b = s_b²/n
// (Welch–Satterthwaite; n − 1 ≤ ν ≤ 2n − 2). Over M bins the family-wise false-alarm rate α is
// kept by Bonferroni: a bin fails when z > k_ν = t_ν⁻¹(1 − α/(2M)). With α = 1 %, a failure means
// the engines differ (or a one-in-a-hundred accident), not that the sets were few.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../io/test_files.hpp"
#include "granflow/dem/lammps_run.hpp"
#include "granflow/dem/profile_run.hpp"
#include "granflow/io/scene.hpp"
#include "lammps_installed.hpp"

namespace granflow::testing {

// P(T ≤ t) of Student's t with ν degrees of freedom, t ≥ 0: ½ + ∫_0^t pdf (Simpson, 2000 panels).
inline double student_t_cdf(double t, double nu) {
  const double c = std::exp(std::lgamma(0.5 * (nu + 1.0)) - std::lgamma(0.5 * nu)) / std::sqrt(nu * M_PI);
  const auto pdf = [&](double x) { return c * std::pow(1.0 + x * x / nu, -0.5 * (nu + 1.0)); };
  const int n = 2000;
  const double h = t / n;
  double sum = pdf(0.0) + pdf(t);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * pdf(i * h);
  return 0.5 + sum * h / 3.0;
}

// t_ν⁻¹(p) for p > ½, by bisection.
inline double student_t_quantile(double p, double nu) {
  double lo = 0.0, hi = 1.0;
  while (student_t_cdf(hi, nu) < p) hi *= 2.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, nu) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Runs both engines on the scene and expects φ and vx to agree in every bin of the flowing bulk
// (φ > 0.3 for both engines) at family-wise false-alarm rate alpha.
inline void expect_engines_agree(const std::string& toml, double alpha) {
  ScratchFolder folder;
  const io::Scene scene = io::parse_scene(toml, "agreement.toml");
  dem::ProfileRunOptions native_options;
  native_options.threads = 1;
  const io::Profiles native = dem::run_profiles(scene, native_options);
  dem::LammpsRunOptions lammps_options;
  lammps_options.work_folder = folder.file("lammps");
  const io::Profiles lammps = dem::run_lammps_profiles(scene, lammps_options);
  std::printf("wall time: native %.1f s, LAMMPS %.1f s\n", native.provenance.wall_time_seconds,
              lammps.provenance.wall_time_seconds);

  const double n = double(scene.run.sets);
  const std::size_t ny = std::min(native.ny(), lammps.ny()), nz = native.nz();
  struct Bin {
    std::string field;
    std::size_t i, k;
    double z, nu;
  };
  std::vector<Bin> bins;
  for (std::size_t i = 0; i < ny; ++i)
    for (std::size_t k = 0; k < nz; ++k) {
      if (!(native.mean.at("phi")(i, k) > 0.3 && lammps.mean.at("phi")(i, k) > 0.3)) continue;
      for (const char* field : {"phi", "vx"}) {
        const double ma = native.mean.at(field)(i, k), mb = lammps.mean.at(field)(i, k);
        const double a = std::pow(native.std.at(field)(i, k), 2) / n, b = std::pow(lammps.std.at(field)(i, k), 2) / n;
        if (!(a + b > 0.0)) continue;
        const double nu = (a + b) * (a + b) / ((a * a + b * b) / (n - 1.0));
        bins.push_back({field, i, k, std::abs(ma - mb) / std::sqrt(a + b), nu});
      }
    }
  ASSERT_GT(bins.size(), 10u) << "too few flowing bins to compare";
  const double p = 1.0 - alpha / (2.0 * double(bins.size()));
  double worst = 0.0;
  for (const Bin& bin : bins) {
    const double k = student_t_quantile(p, bin.nu);
    worst = std::max(worst, bin.z / k);
    EXPECT_LE(bin.z, k) << bin.field << " bin (" << bin.i << ", " << bin.k << "): native "
                        << native.mean.at(bin.field)(bin.i, bin.k) << " ± " << native.std.at(bin.field)(bin.i, bin.k)
                        << ", LAMMPS " << lammps.mean.at(bin.field)(bin.i, bin.k) << " ± "
                        << lammps.std.at(bin.field)(bin.i, bin.k) << ", z = " << bin.z << " > k = " << k;
  }
  std::printf("%zu bin comparisons (φ and vx), largest z/k = %.3f (fails above 1)\n", bins.size(), worst);
}

}  // namespace granflow::testing
