// The cost of a training run: how long the DEM takes to make the profiles the fits are made of.
//
// 1. Throughput on the paper-height training scene in its flowing state (N = 4500, Lx = Lz = 10,
//    β = 28°, μpw = 0.15, fixed bed and ordered layer: the final checkpoint of its long run in
//    data/runs/), on 1 and 2 threads: particle-steps per second, and the wall time per 1000 time
//    units (1000/dt steps of N particles).
// 2. For every shipped steady profile (data/profiles/ and data/profiles/validation/): the time
//    to the steady state after the tilt and the whole simulated time of its run (tilt, wait,
//    sets), read from the file, and that run's wall time at the measured per-particle rate on 1
//    and 2 threads (the rate of item 1 for every N: an estimate for N ≠ 4500).
// 3. Item 1 again with one core taken by a competing job (a thread that spins for the whole
//    measurement): a training run on a shared machine should not be slower on more threads.
//
// usage: training_cost_bench [--steps 2000] [--warm 200] [--threads 1,2]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "granflow/dem/checkpoint.hpp"
#include "granflow/dem/simulation.hpp"
#include "granflow/io/profiles_file.hpp"

namespace dem = granflow::dem;
namespace io = granflow::io;

namespace {

const char* kTrainingState = GRANFLOW_SOURCE_DATA "/runs/paper_b28_n4500_l10_mupw0.15.h5.checkpoint.h5";

std::vector<std::string> shipped_profiles() {
  std::vector<std::string> paths;
  for (const char* folder : {GRANFLOW_SOURCE_DATA "/profiles", GRANFLOW_SOURCE_DATA "/profiles/validation"})
    for (const auto& entry : std::filesystem::directory_iterator(folder))
      if (entry.path().extension() == ".h5") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

double hours(double seconds) { return seconds / 3600.0; }

// Particle-steps per second of `steps` steps from `start` on `threads` threads, after `warm`.
double throughput(const dem::Simulation& start, int threads, long steps, long warm) {
  dem::Simulation sim = start;
  sim.set_threads(threads);
  sim.step(warm);
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return static_cast<double>(steps) * static_cast<double>(sim.particles().size()) / wall;
}

// A competing job for the lifetime of the object: one thread that spins.
class BusyCore {
 public:
  BusyCore()
      : spinner_([this] {
          volatile double x = 1.0;
          while (!stop_.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
        }) {}
  ~BusyCore() {
    stop_ = true;
    spinner_.join();
  }
  BusyCore(const BusyCore&) = delete;
  BusyCore& operator=(const BusyCore&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::thread spinner_;
};

}  // namespace

int main(int argc, char** argv) {
  long steps = 2000, warm = 200;
  std::vector<int> thread_counts{1, 2};
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (a + 1 >= argc) {
      std::fprintf(stderr, "usage: training_cost_bench [--steps N] [--warm N] [--threads 1,2]\n");
      return 64;
    }
    const std::string value = argv[++a];
    if (arg == "--steps") steps = std::stol(value);
    else if (arg == "--warm") warm = std::stol(value);
    else if (arg == "--threads") {
      thread_counts.clear();
      std::stringstream s(value);
      for (std::string item; std::getline(s, item, ',');) thread_counts.push_back(std::stoi(item));
    } else {
      std::fprintf(stderr, "usage: training_cost_bench [--steps N] [--warm N] [--threads 1,2]\n");
      return 64;
    }
  }

  // 1. Throughput on the training scene's flowing state.
  const dem::Simulation start = dem::read_checkpoint(kTrainingState, 1).simulation;
  const double dt = start.model().dt, count = static_cast<double>(start.particles().size());
  std::printf("Training scene (N = %.0f, Lx = Lz = 10, beta 28 deg, mu_pw 0.15, its flowing ordered state), %ld timed "
              "steps after %ld, dt %.0e\n", count, steps, warm, dt);
  std::printf("%-8s %16s %26s\n", "threads", "particle-steps/s", "wall per 1000 time units");
  std::vector<double> rates;
  for (int threads : thread_counts) {
    const double rate = throughput(start, threads, steps, warm);
    rates.push_back(rate);
    // 1000 time units: 1000/dt steps of N particles
    std::printf("%-8d %16.3e %24.2f h\n", threads, rate, hours(1000.0 / dt * count / rate));
    std::fflush(stdout);
  }

  // 2. The shipped runs: time to the steady state, the whole run, its wall time at those rates.
  std::printf("\nShipped steady profiles: time after the tilt to the steady state, the run's simulated time "
              "(tilt + wait + sets), and its wall time at the rates above\n");
  std::printf("%-42s %6s %12s %12s", "profile", "N", "to steady", "whole run");
  for (int threads : thread_counts) std::printf(" %9s", (std::to_string(threads) + " thr.").c_str());
  std::printf("\n");
  for (const std::string& path : shipped_profiles()) {
    const io::Profiles p = io::read_profiles(path);
    const auto& m = p.measurement;
    if (!m.count("steady_state_time") || !m.count("measurement_start") || !m.count("sets") || !m.count("set_time"))
      continue;
    const double n = static_cast<double>(p.scene.particles.count);
    const double whole = m.at("measurement_start") + m.at("sets") * m.at("set_time");
    std::printf("%-42s %6.0f %12.0f %12.0f", std::filesystem::path(path).stem().string().c_str(), n,
                m.at("steady_state_time"), whole);
    for (double rate : rates) std::printf(" %7.1f h", hours(whole / p.scene.run.dt * n / rate));
    std::printf("\n");
  }

  // 3. With one core busy.
  std::printf("\nThe same with one core taken by a competing job (a spinning thread)\n");
  std::printf("%-8s %16s %26s\n", "threads", "particle-steps/s", "wall per 1000 time units");
  {
    const BusyCore competing_job;
    for (int threads : thread_counts) {
      const double rate = throughput(start, threads, steps, warm);
      std::printf("%-8d %16.3e %24.2f h\n", threads, rate, hours(1000.0 / dt * count / rate));
      std::fflush(stdout);
    }
  }
  return 0;
}
