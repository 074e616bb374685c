#pragma once
// Both engines on one small scene, compared over S settled beds (seeds 1…S). For each seed the
// native engine builds the scene's channel (Simulation::channel) and settles it untilted; both
// engines then tilt that one settled bed (ProfileRunOptions::settled, LammpsRunOptions::settled:
// LAMMPS reads it as its data file) and run the same schedule (a transient of exactly
// settle_time: max_steady_wait = 0, then sets × set_time); the profiles of φ and vx are compared
// across the width bin by bin and as rows (z-averaged).
//
// Why seeds, not the spread over sets of one run. The flow is chaotic: from one state a
// perturbation of 1e-10 d grows to 1e-2 d in one time unit and to O(d) in ten (Lyapunov time
// ≈ 0.05), so after a 15-unit transient the two engines (whose round-off differs) are two
// realisations of the flow on one bed. On this thin (≈ 5 d), slowly accelerating flow near arrest
// the realisations differ far more than the 5 sets of one run do (the sets are consecutive 1-unit
// windows of one transient, correlated over several units): the old per-run test (Welch on the
// set spreads) failed native against native with another seed by up to 3.8× its Bonferroni
// threshold. Per-seed row means of vx near the base range 0.04–0.25 for either engine.
//
// Why shared beds. A large part of that spread is the settled packing itself: how the first
// layer locks into the bumps decides how fast the bed starts. Flowing from one bed, the engines'
// realisations of a seed stay correlated through it, so the paired differences below are smaller
// than for independently settled beds (per-seed mean vx over t = 15–20: sd of the difference 0.07
// against 0.13; in the top row of the fast scene 0.08, each engine's own spread 0.16–0.17) and the
// test detects smaller differences. A wrong law decorrelates the pair again (sd 0.16 there with
// μpw doubled): the power against it comes as much from the number of beds as from the sharing. The bed is the native engine's own
// settled state; LAMMPS starts it with every contact history zero (the data file has none), the
// native engine keeps its own — a difference of one step's tangential forces at the tilt.
//
// The statistic. For a bin (or row) let d_s = m_native(s) − m_lammps(s), the difference of the two
// engines' profile means on bed s. The beds are independent, so the d_s are independent and
// identically distributed over seeds; if the engines sample the same flow, E d_s = 0 and
// t = |mean d| / (sd(d)/√S) follows Student's t with ν = S − 1 (the paired t test: valid however
// strongly the two runs on one bed are correlated). The bins and the rows are two families of
// M_b and M_r comparisons (φ and vx where both engines' seed-mean φ > 0.3), each given half the
// family-wise false-alarm rate α by Bonferroni: a comparison fails when t > k = t_ν⁻¹(1 − α/(4M))
// (two-sided). With α = 1 %, a failure means the engines differ (or a one-in-a-hundred accident),
// not that the seeds were few. The smallest difference the test detects is k·sd(d)/√S (printed
// per row). Its power is measured by the same comparison of LAMMPS against native runs with a
// deliberate mapping error from the same beds (e.g. μpw doubled), which must fail.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "../io/test_files.hpp"
#include "granflow/dem/lammps_run.hpp"
#include "granflow/dem/profile_run.hpp"
#include "granflow/dem/settling.hpp"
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

// A change of the scene for a native run (a deliberate mapping error, e.g. μpw doubled).
struct SceneVariant {
  std::string name;
  std::function<void(io::Scene&)> change;
};

// Per seed: the native and LAMMPS profiles from one settled bed, and a native run of each variant
// from the same bed.
struct SharedBedRuns {
  std::vector<io::Profiles> native, lammps;
  std::vector<std::vector<io::Profiles>> variants;  // [variant][seed]
};

inline SharedBedRuns run_on_shared_beds(const std::string& toml, int seeds, const std::vector<SceneVariant>& variants = {}) {
  ScratchFolder folder;
  SharedBedRuns runs;
  runs.variants.resize(variants.size());
  double native_wall = 0.0, lammps_wall = 0.0;
  for (int s = 1; s <= seeds; ++s) {
    io::Scene scene = io::parse_scene(toml, "agreement.toml");
    scene.run.seed = s;
    dem::Simulation bed = dem::Simulation::channel(scene, 1);
    dem::settle_untilted(bed, dem::SettleOptions{});
    dem::ProfileRunOptions native_options;
    native_options.threads = 1;
    native_options.settled = &bed;
    runs.native.push_back(dem::run_profiles(scene, native_options));
    dem::LammpsRunOptions lammps_options;
    lammps_options.work_folder = folder.file("lammps" + std::to_string(s));
    lammps_options.settled = &bed;
    runs.lammps.push_back(dem::run_lammps_profiles(scene, lammps_options));
    native_wall += runs.native.back().provenance.wall_time_seconds;
    lammps_wall += runs.lammps.back().provenance.wall_time_seconds;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      io::Scene changed = scene;
      variants[v].change(changed);
      runs.variants[v].push_back(dem::run_profiles(changed, native_options));
    }
  }
  std::printf("%d shared beds, flow wall time: native %.1f s, LAMMPS %.1f s\n", seeds, native_wall, lammps_wall);
  return runs;
}

// The paired comparisons of two sets of per-seed profiles (a: native, b: LAMMPS) over the flowing
// bulk (seed-mean φ > 0.3 in both): rows and bins, φ and vx.
struct EngineComparison {
  std::vector<PairedComparison> rows, bins;
};

inline EngineComparison paired_comparisons(const std::vector<io::Profiles>& a, const std::vector<io::Profiles>& b) {
  const std::size_t seeds = a.size();
  std::size_t ny = a[0].ny();
  for (std::size_t s = 0; s < seeds; ++s) ny = std::min({ny, a[s].ny(), b[s].ny()});
  const std::size_t nz = a[0].nz();
  const auto seed_mean_phi = [&](const std::vector<io::Profiles>& p, std::size_t i, std::size_t k) {
    double sum = 0.0;
    for (const io::Profiles& q : p) sum += q.mean.at("phi")(i, k);
    return sum / double(p.size());
  };
  const auto flowing = [&](std::size_t i, std::size_t k) { return seed_mean_phi(a, i, k) > 0.3 && seed_mean_phi(b, i, k) > 0.3; };
  EngineComparison c;
  for (std::size_t i = 0; i < ny; ++i) {
    bool row_flowing = true;
    for (std::size_t k = 0; k < nz; ++k) row_flowing = row_flowing && flowing(i, k);
    for (const char* field : {"phi", "vx"}) {
      PairedComparison row{std::string(field) + " row " + std::to_string(i), {}, {}};
      bool row_finite = row_flowing;
      for (std::size_t k = 0; k < nz; ++k) {
        if (!flowing(i, k)) continue;
        PairedComparison bin{std::string(field) + " bin (" + std::to_string(i) + ", " + std::to_string(k) + ")", {}, {}};
        bool finite = true;
        for (std::size_t s = 0; s < seeds; ++s) {
          bin.a.push_back(a[s].mean.at(field)(i, k));
          bin.b.push_back(b[s].mean.at(field)(i, k));
          finite = finite && std::isfinite(bin.a.back()) && std::isfinite(bin.b.back());
        }
        if (finite) c.bins.push_back(bin);
        row_finite = row_finite && finite;
      }
      if (!row_finite) continue;
      for (std::size_t s = 0; s < seeds; ++s) {
        double sa = 0.0, sb = 0.0;
        for (std::size_t k = 0; k < nz; ++k) sa += a[s].mean.at(field)(i, k), sb += b[s].mean.at(field)(i, k);
        row.a.push_back(sa / double(nz));
        row.b.push_back(sb / double(nz));
      }
      c.rows.push_back(row);
    }
  }
  return c;
}

// The Bonferroni threshold k of a family of M comparisons at family-wise rate alpha (half of it
// for each of the two families), ν = S − 1.
inline double paired_threshold(std::size_t comparisons, std::size_t seeds, double alpha) {
  return student_t_quantile(1.0 - alpha / (4.0 * double(comparisons)), double(seeds - 1));
}

// Largest t/k over rows and bins (the test fails above 1), printing each row when asked.
inline double largest_t_over_k(const EngineComparison& c, std::size_t seeds, double alpha, bool print_rows,
                               std::string* worst_what = nullptr) {
  double worst = 0.0;
  for (const auto* family : {&c.rows, &c.bins}) {
    const double k = paired_threshold(family->size(), seeds, alpha);
    for (const PairedComparison& p : *family) {
      const double r = p.t() / k;
      if (r > worst && worst_what) *worst_what = p.what;
      worst = std::max(worst, r);
      if (print_rows && family == &c.rows)
        std::printf("%-9s native %.4f ± %.4f  LAMMPS %.4f ± %.4f (mean ± sd over beds)  sd(d) %.4f  t/k = %.2f, detects |Δ| > %.3f\n",
                    p.what.c_str(), p.mean(p.a), p.sd(p.a), p.mean(p.b), p.sd(p.b), p.sd(p.d()), r,
                    k * p.sd(p.d()) / std::sqrt(double(seeds)));
    }
  }
  return worst;
}

// Expects φ and vx of the two engines to agree in every bin and row of the flowing bulk at
// family-wise false-alarm rate alpha (see above), and every variant (a native run with a mapping
// error) to be rejected: its largest t/k above 1.
inline void expect_engines_agree(const std::string& toml, int seeds, double alpha, const std::vector<SceneVariant>& variants = {}) {
  ASSERT_GE(seeds, 3) << "the paired test needs a few seeds";
  const SharedBedRuns runs = run_on_shared_beds(toml, seeds, variants);
  const EngineComparison c = paired_comparisons(runs.native, runs.lammps);
  ASSERT_GT(c.bins.size(), 10u) << "too few flowing bins to compare";
  ASSERT_GE(c.rows.size(), 4u) << "too few flowing rows to compare";
  const std::size_t S = std::size_t(seeds);
  for (const auto* family : {&c.rows, &c.bins}) {
    const double k = paired_threshold(family->size(), S, alpha);
    for (const PairedComparison& p : *family)
      EXPECT_LE(p.t(), k) << p.what << ": native " << p.mean(p.a) << " ± " << p.sd(p.a) << ", LAMMPS " << p.mean(p.b) << " ± "
                          << p.sd(p.b) << " over " << seeds << " beds, paired t = " << p.t() << " > k = " << k;
  }
  std::printf("%zu row and %zu bin comparisons (φ and vx), largest t/k = %.3f (fails above 1)\n", c.rows.size(),
              c.bins.size(), largest_t_over_k(c, S, alpha, true));
  for (std::size_t v = 0; v < variants.size(); ++v) {
    std::string what;
    const EngineComparison w = paired_comparisons(runs.variants[v], runs.lammps);
    std::printf("native with %s against LAMMPS:\n", variants[v].name.c_str());
    const double worst = largest_t_over_k(w, S, alpha, true, &what);
    std::printf("native with %s: largest t/k = %.3f (%s; rejected above 1)\n", variants[v].name.c_str(), worst, what.c_str());
    EXPECT_GT(worst, 1.0) << "the test does not reject native runs with " << variants[v].name;
  }
}

}  // namespace granflow::testing
