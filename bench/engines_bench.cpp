// Both DEM engines on one scene, one table: particle-steps per second over the measurement windows
// (native: OpenMP threads; LAMMPS: MPI ranks, from its "Loop time") and the end-to-end wall time
// of the whole profile run (settling, transient, sets, coarse graining). Rounds alternate the
// engines so that ratios within a round are what counts on a shared, noisy machine.
//   engines_bench [SCENE.toml] [--rounds R] [--workers 1,2]
// Default scene: data/scenes/quick_b26_n1500_mupw0.1.toml with a short schedule (settle_time 2,
// 2 sets of 2, samples every 0.5).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "granflow/dem/lammps_run.hpp"
#include "granflow/dem/profile_run.hpp"
#include "granflow/io/scene.hpp"

int main(int argc, char** argv) {
  using namespace granflow;
  std::string scene_path = std::string(GRANFLOW_SOURCE_DATA) + "/scenes/quick_b26_n1500_mupw0.1.toml";
  int rounds = 2;
  std::vector<int> workers = {1};
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--rounds" && a + 1 < argc) rounds = std::atoi(argv[++a]);
    else if (arg == "--workers" && a + 1 < argc) {
      workers.clear();
      for (const char* p = argv[++a]; *p;) {
        workers.push_back(std::atoi(p));
        while (*p && *p != ',') ++p;
        if (*p) ++p;
      }
    } else scene_path = arg;
  }
  io::Scene scene = io::read_scene_file(scene_path);
  if (argc < 2 || scene_path.find("quick_b26_n1500") != std::string::npos) {
    scene.run.settle_time = 2.0;
    scene.run.max_steady_wait = 0.0;
    scene.run.sets = 2;
    scene.run.set_time = 2.0;
    scene.run.sample_interval = 0.5;
  }
  const std::string folder = (std::filesystem::temp_directory_path() / "granflow-engines-bench").string();
  std::printf("scene %s: N = %lld, settle_time %g, %lld sets of %g, samples every %g\n\n", scene_path.c_str(),
              static_cast<long long>(scene.particles.count), scene.run.settle_time,
              static_cast<long long>(scene.run.sets), scene.run.set_time, scene.run.sample_interval);
  std::printf("| round | threads / ranks | native particle-steps/s | LAMMPS particle-steps/s | native / LAMMPS | "
              "native wall s | LAMMPS wall s | LAMMPS / native wall |\n|---|---|---|---|---|---|---|---|\n");
  for (int r = 1; r <= rounds; ++r)
    for (int w : workers) {
      dem::ProfileRunOptions native_options;
      native_options.threads = w;
      const io::Profiles native = dem::run_profiles(scene, native_options);
      dem::LammpsRunOptions lammps_options;
      lammps_options.ranks = w;
      lammps_options.work_folder = folder;
      const io::Profiles lammps = dem::run_lammps_profiles(scene, lammps_options);
      const auto& a = native.provenance;
      const auto& b = lammps.provenance;
      std::printf("| %d | %d | %.3g | %.3g | %.2f | %.1f | %.1f | %.2f |\n", r, w, a.particle_steps_per_second,
                  b.particle_steps_per_second, a.particle_steps_per_second / b.particle_steps_per_second,
                  a.wall_time_seconds, b.wall_time_seconds, b.wall_time_seconds / a.wall_time_seconds);
      std::fflush(stdout);
    }
  std::filesystem::remove_all(folder);
  return 0;
}
