#pragma once
// Both engines on one small scene, compared over S independent initial states (seeds 1…S). For
// each seed both engines start from the same state (Simulation::channel: the same base, particles,
// diameters and velocities; LAMMPS gets them as its data file) and run the same schedule (settle,
// tilt, a transient of exactly settle_time: max_steady_wait = 0, then sets × set_time); the
// profiles of φ and vx are compared across the width bin by bin and as rows (z-averaged).
//
// Why seeds, not the spread over sets of one run. The flow is chaotic: from one state a
// perturbation of 1e-10 d grows to 1e-2 d in one time unit and to O(d) in ten (Lyapunov time
// ≈ 0.05), so after settling and a 15-unit transient the two engines (whose round-off differs) are
// two independent realisations, exactly as two seeds of one engine are. On this thin (≈ 5 d),
// slowly accelerating flow near arrest the realisations differ far more than the 5 sets of one run
// do (the sets are consecutive 1-unit windows of one transient, correlated over several units): the
// old per-run test (Welch on the set spreads) failed native against native with another seed by
// up to 3.8× its Bonferroni threshold, worse than native against LAMMPS (1.9×). Per-seed row means
// of vx near the base range 0.04–0.25 for either engine. The spread that measures whether the
// engines sample one flow is therefore the spread over independent initial states.
//
// The statistic. For a bin (or row) let d_s = m_native(s) − m_lammps(s), the difference of the two
// engines' profile means for seed s. The d_s are independent and identically distributed over
// seeds (each seed an independent state); if the engines sample the same flow, E d_s = 0 and
// t = |mean d| / (sd(d)/√S) follows Student's t with ν = S − 1 (the paired t test: valid whether
// or not the two engines' runs of one seed stay correlated). The bins and the rows are two
// families of M_b and M_r comparisons (φ and vx where both engines' seed-mean φ > 0.3), each given
// half the family-wise false-alarm rate α by Bonferroni: a comparison fails when
// t > t_ν⁻¹(1 − α/(4M)). With α = 1 %, a failure means the engines differ (or a one-in-a-hundred
// accident), not that the seeds were few. The smallest difference the test detects is
// k·sd(d)/√S (printed per row): a few 0.01 in φ, 0.1–0.4 in vx on the fast scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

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

// One comparison: the per-seed values of one engine minus the other's.
struct PairedComparison {
  std::string what;               // "phi bin (1, 2)", "vx row 3"
  std::vector<double> a, b;       // native, LAMMPS, one per seed
  double mean(const std::vector<double>& v) const {
    double s = 0.0;
    for (double x : v) s += x;
    return s / double(v.size());
  }
  double sd(const std::vector<double>& v) const {
    const double m = mean(v);
    double s = 0.0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / double(v.size() - 1));
  }
  std::vector<double> d() const {
    std::vector<double> out(a.size());
    for (std::size_t s = 0; s < a.size(); ++s) out[s] = a[s] - b[s];
    return out;
  }
  double t() const {
    const std::vector<double> dd = d();
    const double m = mean(dd), e = sd(dd) / std::sqrt(double(dd.size()));
    return e > 0.0 ? std::abs(m) / e : (m == 0.0 ? 0.0 : INFINITY);
  }
};

// Runs both engines on the scene for seeds 1…seeds and expects φ and vx to agree in every bin and
// row of the flowing bulk (seed-mean φ > 0.3 for both engines) at family-wise false-alarm rate
// alpha (see above).
inline void expect_engines_agree(const std::string& toml, int seeds, double alpha) {
  ASSERT_GE(seeds, 3) << "the paired test needs a few seeds";
  ScratchFolder folder;
  std::vector<io::Profiles> native, lammps;
  double native_wall = 0.0, lammps_wall = 0.0;
  for (int s = 1; s <= seeds; ++s) {
    io::Scene scene = io::parse_scene(toml, "agreement.toml");
    scene.run.seed = s;
    dem::ProfileRunOptions native_options;
    native_options.threads = 1;
    native.push_back(dem::run_profiles(scene, native_options));
    dem::LammpsRunOptions lammps_options;
    lammps_options.work_folder = folder.file("lammps" + std::to_string(s));
    lammps.push_back(dem::run_lammps_profiles(scene, lammps_options));
    native_wall += native.back().provenance.wall_time_seconds;
    lammps_wall += lammps.back().provenance.wall_time_seconds;
  }
  std::printf("%d seeds, wall time: native %.1f s, LAMMPS %.1f s\n", seeds, native_wall, lammps_wall);

  std::size_t ny = native[0].ny();
  for (int s = 0; s < seeds; ++s) ny = std::min({ny, native[s].ny(), lammps[s].ny()});
  const std::size_t nz = native[0].nz();
  const auto seed_mean_phi = [&](const std::vector<io::Profiles>& p, std::size_t i, std::size_t k) {
    double sum = 0.0;
    for (const io::Profiles& q : p) sum += q.mean.at("phi")(i, k);
    return sum / double(p.size());
  };
  std::vector<PairedComparison> bins, rows;
  for (std::size_t i = 0; i < ny; ++i) {
    bool row_flowing = true;
    for (std::size_t k = 0; k < nz; ++k)
      row_flowing = row_flowing && seed_mean_phi(native, i, k) > 0.3 && seed_mean_phi(lammps, i, k) > 0.3;
    for (const char* field : {"phi", "vx"}) {
      PairedComparison row{std::string(field) + " row " + std::to_string(i), {}, {}};
      bool row_finite = row_flowing;
      for (std::size_t k = 0; k < nz; ++k) {
        if (!(seed_mean_phi(native, i, k) > 0.3 && seed_mean_phi(lammps, i, k) > 0.3)) continue;
        PairedComparison bin{std::string(field) + " bin (" + std::to_string(i) + ", " + std::to_string(k) + ")", {}, {}};
        bool finite = true;
        for (int s = 0; s < seeds; ++s) {
          bin.a.push_back(native[s].mean.at(field)(i, k));
          bin.b.push_back(lammps[s].mean.at(field)(i, k));
          finite = finite && std::isfinite(bin.a.back()) && std::isfinite(bin.b.back());
        }
        if (finite) bins.push_back(bin);
        row_finite = row_finite && finite;
      }
      if (!row_finite) continue;
      for (int s = 0; s < seeds; ++s) {
        double a = 0.0, b = 0.0;
        for (std::size_t k = 0; k < nz; ++k) a += native[s].mean.at(field)(i, k), b += lammps[s].mean.at(field)(i, k);
        row.a.push_back(a / double(nz));
        row.b.push_back(b / double(nz));
      }
      rows.push_back(row);
    }
  }
  ASSERT_GT(bins.size(), 10u) << "too few flowing bins to compare";
  ASSERT_GE(rows.size(), 4u) << "too few flowing rows to compare";
  const double nu = double(seeds - 1);
  double worst = 0.0;
  for (auto* family : {&rows, &bins}) {
    const double k = student_t_quantile(1.0 - alpha / (4.0 * double(family->size())), nu);
    for (const PairedComparison& c : *family) {
      const double t = c.t();
      worst = std::max(worst, t / k);
      if (family == &rows)
        std::printf("%-9s native %.4f ± %.4f  LAMMPS %.4f ± %.4f (mean ± sd over seeds)  t/k = %.2f, detects |Δ| > %.3f\n",
                    c.what.c_str(), c.mean(c.a), c.sd(c.a), c.mean(c.b), c.sd(c.b), t / k,
                    k * c.sd(c.d()) / std::sqrt(double(seeds)));
      EXPECT_LE(t, k) << c.what << ": native " << c.mean(c.a) << " ± " << c.sd(c.a) << ", LAMMPS " << c.mean(c.b) << " ± "
                      << c.sd(c.b) << " over " << seeds << " seeds, paired t = " << t << " > k = " << k;
    }
  }
  std::printf("%zu row and %zu bin comparisons (φ and vx), largest t/k = %.3f (fails above 1)\n", rows.size(), bins.size(),
              worst);
}

}  // namespace granflow::testing
