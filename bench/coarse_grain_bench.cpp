// Cost of one measurement sample (coarse graining into 1 × 1 bins, q6, stress) for a dense random
// packing of the reference paper's size, against the cost of the DEM steps between samples.
// Run: build/bench/coarse_grain_bench
#include <benchmark/benchmark.h>

#include <random>

#include "granflow/dem/coarse_grain.hpp"

namespace {

using namespace granflow::dem;

// N particles of diameter 1 ± 5 % on a jittered simple-cubic-like arrangement filling Lx × H × Lz,
// with ~3 contacts each (the paper's dense flow has about that many).
MeasurementFrame dense_frame(int n, double length, double width) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1), d(0.95, 1.05);
  MeasurementFrame f;
  f.length = length;
  f.width = width;
  const int nx = int(length), nz = int(width) - 1;
  for (int p = 0; p < n; ++p) {
    int i = p % nx, k = (p / nx) % nz, j = p / (nx * nz);
    double dia = d(rng);
    f.position.push_back({i + 0.5 + jitter(rng), j * 0.95 + 0.5 + jitter(rng), -0.5 * width + 1.0 + k + jitter(rng)});
    f.velocity.push_back({0.1 * j, jitter(rng), jitter(rng)});
    f.diameter.push_back(dia);
    f.mass.push_back(dia * dia * dia);
  }
  for (std::size_t p = 0; p < f.size(); ++p) {
    for (int c = 0; c < 3; ++c) {
      Vec3 r{jitter(rng) * 5, 0.9, jitter(rng) * 5};
      f.contacts.push_back({{0.0, 10.0, 0.0}, r, f.position[p], true});
    }
  }
  return f;
}

void BM_Sample(benchmark::State& state, std::set<std::string> fields) {
  const int n = int(state.range(0));
  MeasurementFrame frame = dense_frame(n, 20.0, 10.0);
  BinGrid grid = BinGrid::make(20.0, 10.0, double(n) / 180.0 + 2.0, 1.0, 1.0, 0.05);
  CoarseGrainOptions options;
  options.fields = std::move(fields);
  CrossSectionAccumulator acc(grid, options);
  for (auto _ : state) acc.add_sample(frame);
  state.counters["particles/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Sample, all_fields, std::set<std::string>{})->Arg(3000)->Arg(9000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sample, phi_vx_only, std::set<std::string>{"phi", "vx"})->Arg(9000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sample, q6_only, std::set<std::string>{"q6"})->Arg(9000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sample, stress_only, std::set<std::string>{"pressure"})->Arg(9000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
