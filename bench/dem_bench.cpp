// DEM throughput on the reference channel scene (Lx 20, Lz 10, β 28°, μpw 1e-4, L3 with
// kn 2e5, kt/kn 2/7, e 0.88, μp 0.5, dt 1e-4): particle-steps per second with 1 and 2 threads,
// N = 3000 and N = 9000, on a dense flowing state.
//
// The states: LAMMPS data files written from LAMMPS's own flowing restarts of the reference
// scene (2 time units after the tilt; docs/lammps.md), so both engines time the same state and the same steps:
//   printf 'read_restart flow_3000_0.0001.restart\nwrite_data flow_3000.data\n' | lmp
// Without them (or with --own), granflow makes its own: build the scene from seed 1, settle it
// untilted, tilt to 28° and flow 2 time units (cached as a checkpoint in the working folder).
//
// usage: dem_bench [--data3000 FILE] [--data9000 FILE] [--steps 5000] [--warm 500] [--skin 0.2]
//                  [--threads 1,2] [--sizes 3000,9000] [--own]
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "granflow/dem/checkpoint.hpp"
#include "granflow/dem/settling.hpp"
#include "granflow/dem/simulation.hpp"
#include "granflow/io/scene.hpp"

namespace dem = granflow::dem;

namespace {

// CPU time of the whole process (all threads): on a shared machine the wall time of a run
// depends on the others' load, its CPU time much less.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

constexpr double kPi = 3.14159265358979323846;

granflow::io::Scene reference_scene(long count) {
  granflow::io::Scene scene;
  scene.channel.length = 20.0;
  scene.channel.width = 10.0;
  scene.channel.inclination_deg = 28.0;
  scene.channel.wall_friction = 1e-4;
  scene.particles.count = count;
  return scene;
}

// A LAMMPS data file (atom_style sphere): type 1 flowing, type 2 the base (shifted down 1.2 d so
// that its centres are in −1.2 ≤ y ≤ 0, as in granflow).
dem::Simulation from_lammps_data(const std::string& path, const dem::Model& model) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  struct Atom {
    int type;
    double d, rho, x, y, z, v[6];
  };
  std::map<long, Atom> atoms;
  enum { none, atoms_section, velocities } section = none;
  while (std::getline(in, line)) {
    if (line.rfind("Atoms", 0) == 0) { section = atoms_section; continue; }
    if (line.rfind("Velocities", 0) == 0) { section = velocities; continue; }
    if (!line.empty() && std::isalpha(static_cast<unsigned char>(line[0]))) { section = none; continue; }
    std::istringstream s(line);
    long id;
    if (!(s >> id)) continue;
    if (section == atoms_section) {
      Atom a{};
      s >> a.type >> a.d >> a.rho >> a.x >> a.y >> a.z;
      atoms[id] = a;
    } else if (section == velocities) {
      Atom& a = atoms[id];
      for (double& v : a.v) s >> v;
    }
  }
  dem::ParticleState particles;
  dem::BumpyBase base;
  std::int64_t next = 0;
  for (const auto& [id, a] : atoms) {
    if (a.type == 2) {
      base.x.push_back(a.x), base.y.push_back(a.y - 1.2), base.z.push_back(a.z);
      base.radius = 0.5 * a.d;
      continue;
    }
    particles.add(next++, a.x, a.y - 1.2, a.z, a.d, granflow::io::kParticleDensity);
    particles.vx.back() = a.v[0], particles.vy.back() = a.v[1], particles.vz.back() = a.v[2];
    particles.wx.back() = a.v[3], particles.wy.back() = a.v[4], particles.wz.back() = a.v[5];
  }
  return dem::Simulation(model, std::move(particles), std::move(base), 1);
}

dem::Simulation own_state(long count) {
  const std::string cache = "dem_bench_state_" + std::to_string(count) + ".h5";
  if (std::filesystem::exists(cache)) return dem::read_checkpoint(cache, 1).simulation;
  granflow::io::Scene scene = reference_scene(count);
  dem::Simulation sim = dem::Simulation::channel(scene, 0);
  dem::settle_untilted(sim, {});
  sim.set_gravity(dem::gravity_at_inclination(28.0 * kPi / 180.0));
  sim.advance(2.0, "flowing");
  dem::write_checkpoint(cache, sim);
  return dem::read_checkpoint(cache, 1).simulation;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<long, std::string> data;
  long steps = 5000, warm = 500;
  double skin = 0.2;
  bool own = false;
  std::vector<int> thread_counts{1, 2};
  std::vector<long> sizes{3000, 9000};
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "dem_bench: %s needs a value\n", arg.c_str());
        std::exit(64);
      }
      return argv[++a];
    };
    if (arg == "--data3000") data[3000] = value();
    else if (arg == "--data9000") data[9000] = value();
    else if (arg == "--steps") steps = std::stol(value());
    else if (arg == "--warm") warm = std::stol(value());
    else if (arg == "--skin") skin = std::stod(value());
    else if (arg == "--own") own = true;
    else if (arg == "--sizes") {
      sizes.clear();
      std::stringstream s(value());
      std::string item;
      while (std::getline(s, item, ',')) sizes.push_back(std::stol(item));
    }
    else if (arg == "--threads") {
      thread_counts.clear();
      std::stringstream s(value());
      std::string item;
      while (std::getline(s, item, ',')) thread_counts.push_back(std::stoi(item));
    } else {
      std::fprintf(stderr, "usage: dem_bench [--data3000 F] [--data9000 F] [--steps N] [--warm N] [--skin S] [--threads 1,2] [--own]\n");
      return 64;
    }
  }
  std::printf("granflow DEM throughput, reference channel (Lx 20, Lz 10, beta 28 deg, mu_pw 1e-4), "
              "%ld timed steps after %ld warm-up steps, skin %.2f\n", steps, warm, skin);
  std::printf("%-7s %-8s %-8s %16s %14s %16s %10s %12s\n", "N", "state", "threads", "particle-steps/s", "per thread",
              "per CPU-second", "rebuilds", "pairs/part.");
  for (long count : sizes) {
    dem::Model model = dem::model_from_scene(reference_scene(count));
    model.gravity = dem::gravity_at_inclination(28.0 * kPi / 180.0);
    model.skin = skin;
    const bool lammps = !own && data.count(count);
    dem::Simulation start = lammps ? from_lammps_data(data[count], model) : own_state(count);
    if (!lammps) start.set_gravity(model.gravity);
    for (int threads : thread_counts) {
      dem::Simulation sim = start;
      sim.set_threads(threads);
      sim.step(warm);
      const std::int64_t builds_before = sim.neighbours().builds;
      const auto t0 = std::chrono::steady_clock::now();
      const double cpu0 = process_cpu_seconds();
      sim.step(steps);
      const double cpu = process_cpu_seconds() - cpu0;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = static_cast<double>(steps) * static_cast<double>(sim.particles().size()) / wall;
      const double pairs = static_cast<double>(sim.neighbours().pairs.size()) / static_cast<double>(sim.particles().size());
      const double cpu_rate = static_cast<double>(steps) * static_cast<double>(sim.particles().size()) / cpu;
      std::printf("%-7zu %-8s %-8d %16.3e %14.3e %16.3e %10lld %12.2f\n", sim.particles().size(), lammps ? "lammps" : "own",
                  threads, rate, rate / threads, cpu_rate, static_cast<long long>(sim.neighbours().builds - builds_before), pairs);
      std::fflush(stdout);
    }
  }
  return 0;
}
