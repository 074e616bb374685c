// Fit time of the Ceres rheology fit against the number of bins (prints a table).
//   cmake --build build --target fit_bench && build/bench/fit_bench
// Two more modes serve the comparison with scipy's curve_fit (bench/fit_scipy.py drives them):
//   fit_bench --write-csv DIR            writes DIR/fit_1000.csv, fit_10000.csv, fit_100000.csv
//   fit_bench --time-csv FILE [--repeats N]
// The second times N complete fits of a CSV file as `granflow fit` does them with its defaults
// (read the CSV, select the bins, fit both states independently with the scaled covariance) in
// thread CPU time after one untimed fit, and prints the times and each state's parameters and
// standard errors.
// Synthetic noisy bins (the paper's Table I, σ_μ = 0.01, σ_φ = 0.004, I from 0.01 to 1), half
// disordered and half ordered; each row is the median over repeated complete fits (input checks,
// starting values, Ceres solve, covariance) of both states, in thread CPU time (what the fit
// costs, robust to other jobs on the machine) and wall time; "first" is the row's first fit.
// The repeated fits depend on the heap's state: glibc returns freed memory to the kernel and
// page faults it back on the next fit (expensive in a VM), more or less depending on what ran
// before, so a row can vary by up to 2× with the order of the rows.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "granflow/fitting/bin_selection.hpp"
#include "granflow/fitting/csv_data.hpp"
#include "granflow/fitting/rheology_fit.hpp"

namespace {

using namespace granflow::fitting;

FitData noisy_bins(const RheologyParameters& p, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(std::log(0.01), std::log(1.0));
  FitData bins(n);
  for (FitBin& b : bins) {
    b.I = std::exp(uniform(rng));
    b.mu = friction_coefficient(b.I, p.mu_s, p.mu_m, p.I0) + 0.01 * normal(rng);
    b.phi = volume_fraction(b.I, p.phi_max, p.a, p.b) + 0.004 * normal(rng);
    b.q6 = p.q6;
    b.mu_std = 0.01, b.phi_std = 0.004;
  }
  return bins;
}

double thread_cpu_ms() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

struct Row {
  double cold_cpu_ms;  // the first fit of a row: its memory is fresh from the kernel (page faults)
  double cpu_ms, wall_ms;
  int iterations;  // of the disordered and the ordered fit (the same problem when shared)
  int ordered_iterations;
  double I0_error;  // standard error of I0 (disordered), to show the fit is real
};

Row time_fit(const std::vector<FitGroup>& groups, const FitOptions& options) {
  std::vector<double> cpu, wall;
  StateFit first, second;
  const double cold0 = thread_cpu_ms();
  fit_rheology(groups, options);
  const double cold = thread_cpu_ms() - cold0;
  auto start_all = std::chrono::steady_clock::now();
  while (cpu.size() < 5 || (cpu.size() < 200 && std::chrono::steady_clock::now() - start_all < std::chrono::seconds(1))) {
    const double c0 = thread_cpu_ms();
    auto start = std::chrono::steady_clock::now();
    std::vector<StateFit> fits = fit_rheology(groups, options);
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    cpu.push_back(thread_cpu_ms() - c0);
    first = fits[0];
    second = fits[1];
  }
  std::sort(cpu.begin(), cpu.end());
  std::sort(wall.begin(), wall.end());
  return {cold, cpu[cpu.size() / 2], wall[wall.size() / 2], first.iterations, second.iterations,
          first.standard_error[2]};
}

const RheologyParameters kDisordered{0.08, 0.38, 0.73, 0.38, 0.59, 0.18, 1.18};
const RheologyParameters kOrdered{0.94, 0.33, 0.56, 0.38, 0.67, 0.08, 1.18};

// Rows alternate between the two states; nine significant digits, as a DEM post-processor writes.
int write_csv_files(const std::string& folder) {
  for (std::size_t n : {1000u, 10000u, 100000u}) {
    const FitData dis = noisy_bins(kDisordered, n / 2, 1), ord = noisy_bins(kOrdered, n / 2, 2);
    const std::string path = folder + "/fit_" + std::to_string(n) + ".csv";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "fit_bench: cannot write %s\n", path.c_str());
      return 1;
    }
    std::fprintf(f, "I,mu,phi,q6,mu_std,phi_std\n");
    for (std::size_t i = 0; i < n / 2; ++i)
      for (const FitBin* b : {&dis[i], &ord[i]})
        std::fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", b->I, b->mu, b->phi, b->q6, *b->mu_std, *b->phi_std);
    std::fclose(f);
    std::printf("%s\n", path.c_str());
  }
  return 0;
}

// `granflow fit FILE` without its printing: read, select, fit both states.
std::vector<StateFit> fit_csv(const std::string& path) {
  BinSelection selection = select_bins(read_csv_data(path), SelectionRules{});
  std::vector<FitGroup> groups;
  groups.push_back({"disordered", std::move(selection.disordered)});
  groups.push_back({"ordered", std::move(selection.ordered)});
  return fit_rheology(groups, FitOptions{});
}

int time_csv(const std::string& path, int repeats) {
  quiet_solver_logging();
  std::vector<StateFit> fits = fit_csv(path);  // untimed: warm the heap, as scipy's process is
  std::printf("cpu_ms");
  for (int r = 0; r < repeats; ++r) {
    const double c0 = thread_cpu_ms();
    fits = fit_csv(path);
    std::printf(" %.4f", thread_cpu_ms() - c0);
  }
  std::printf("\n");
  for (const StateFit& f : fits) {
    std::printf("%s", f.name.c_str());
    for (Parameter p : kParameters) std::printf(" %.17g", value_of(f.parameters, p));
    for (double e : f.standard_error) std::printf(" %.17g", e);
    std::printf(" %d\n", f.iterations);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--write-csv") == 0) return write_csv_files(argv[2]);
  if ((argc == 3 || argc == 5) && std::strcmp(argv[1], "--time-csv") == 0)
    return time_csv(argv[2], argc == 5 && std::strcmp(argv[3], "--repeats") == 0 ? std::stoi(argv[4]) : 1);
  if (argc != 1) {
    std::fprintf(stderr, "usage: fit_bench | fit_bench --write-csv DIR | fit_bench --time-csv FILE [--repeats N]\n");
    return 2;
  }
  const RheologyParameters &dis = kDisordered, &ord = kOrdered;
  std::printf("granflow fit_bench: complete fit of both states (checks, start, Ceres, covariance), 1 thread\n");
  std::printf("%8s  %-20s %13s %9s %9s %7s %10s\n", "bins", "mode", "first cpu ms", "cpu ms", "wall ms", "iter",
              "stderr I0");
  struct Mode {
    const char* name;
    FitOptions options;
  };
  FitOptions shared;
  shared.shared = {Parameter::I0, Parameter::b};
  FitOptions huber;
  huber.robust = RobustLoss::huber;
  const std::vector<Mode> modes = {{"independent", {}}, {"shared I0,b", shared}, {"independent, Huber", huber}};
  for (std::size_t n : {1000u, 10000u, 100000u}) {
    std::vector<FitGroup> groups = {{"disordered", noisy_bins(dis, n / 2, 1)}, {"ordered", noisy_bins(ord, n / 2, 2)}};
    for (const Mode& m : modes) {
      Row r = time_fit(groups, m.options);
      std::printf("%8zu  %-20s %13.2f %9.2f %9.2f %3d+%-3d %10.2e\n", n, m.name, r.cold_cpu_ms, r.cpu_ms, r.wall_ms,
                  r.iterations, r.ordered_iterations, r.I0_error);
      std::fflush(stdout);
    }
  }
  return 0;
}
