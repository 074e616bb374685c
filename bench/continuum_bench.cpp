// Work–precision of the continuum solver: run time against error, over grid sizes, tolerances
// and both SUNDIALS solvers.
// - 1D: against the analytic Bagnold profile.
// - 2D: the reference paper's cross-section (H = 40, W = 10, μw = 0.1, β = 28°, disordered
//   Table I rheology) against a 4× refined solution.
// - The order field (the closure's screened Poisson solve) against its 1D limit
//   cosh(z/ℓ)/cosh(W/2ℓ).
// - A whole prediction from the scene alone (the shipped fit's closure at μpw = 0.15, the height
//   from the particle count) against a refined one, and its time on every shipped steady scene
//   beside the same prediction with the DEM's q6 map.
// - The nonlocal rheology beside the local one on the same scene (run time and the fixed bed
//   against refined), and its fixed point against one Newton system.
// Run: build/bench/continuum_bench [--quick] [--methods kinsol,cvode]
// (--quick: coarser reference and no ny > 256 in 1D; the CVODE rows of the cross-section take
// minutes, --methods kinsol leaves them out)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <ctime>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "granflow/continuum/order_field.hpp"
#include "granflow/continuum/prediction.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/error.hpp"
#include "granflow/pipeline/shipped_data.hpp"
#include "../tests/continuum/continuum_scenes.hpp"

using namespace granflow;

namespace {

using testing::table_one;

// The tests' channel at the paper's β = 28°, with the solver method and grid stretching set.
io::Scene scene_of(double H, const std::string& walls, double mu_w, int ny, int nz, double tolerance,
                   const std::string& method, double stretching = 0.0) {
  io::Scene s = testing::channel_scene(H, 28.0, walls, mu_w, ny, nz, tolerance);
  s.continuum.method = io::choice_named<io::SolverMethod>(method);
  s.continuum.stretching = stretching;
  return s;
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The fastest of a few runs (at least 3, until 0.3 s are spent), in seconds of wall time and of
// this thread's CPU time (the machine is shared: CPU time is the steadier of the two).
struct Timing {
  double wall = HUGE_VAL, cpu = HUGE_VAL;
};
template <class F>
Timing best_time(F&& run) {
  Timing best;
  double spent = 0.0;
  for (int i = 0; i < 50 && (i < 3 || spent < 0.3); ++i) {
    auto t0 = std::chrono::steady_clock::now();
    double c0 = thread_cpu_seconds();
    run();
    double cpu = thread_cpu_seconds() - c0;
    double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best.wall = std::min(best.wall, t);
    best.cpu = std::min(best.cpu, cpu);
    spent += t;
  }
  return best;
}

void bagnold_table(const fitting::Rheology& r, bool quick, const std::vector<std::string>& methods) {
  const double H = 40.0, beta = 28.0 * std::numbers::pi / 180.0;
  const auto& d = r.disordered;
  const double I_beta = fitting::inertial_number_for_friction(std::tan(beta), d);
  const double phi = fitting::volume_fraction(I_beta, d.phi_max, d.a, d.b);
  auto exact = [&](double y) {
    return 2.0 / 3.0 * I_beta * std::sqrt(phi * std::cos(beta)) * (std::pow(H, 1.5) - std::pow(H - y, 1.5));
  };
  std::printf("\n1D Bagnold profile (H = 40, beta = 28 deg, frictionless walls): error = max|u - u_exact| / u_exact(H)\n");
  std::printf("%-7s %6s %9s %12s %10s %10s %8s %8s\n", "method", "ny", "tolerance", "error", "wall [ms]", "cpu [ms]",
              "Newton", "steps");
  for (const std::string& method_name : methods) {
    const char* method = method_name.c_str();
    for (double tol : {1e-4, 1e-6, 1e-8}) {
      for (int ny : {16, 32, 64, 128, 256, 512, 1024}) {
        if (quick && ny > 256) continue;
        io::Scene s = scene_of(H, "frictionless", 0.0, ny, 1, tol, method);
        continuum::Prediction p;
        Timing t = best_time([&] { p = continuum::predict(s, r, continuum::uniform_q6(d.q6)); });
        double err = 0.0;
        for (int j = 0; j < ny; ++j) err = std::max(err, std::abs(p.field.map("vx")(j, 0) - exact(p.field.y[j])));
        std::printf("%-7s %6d %9.0e %12.3e %10.3f %10.3f %8ld %8ld\n", method, ny, tol, err / exact(H), 1e3 * t.wall,
                    1e3 * t.cpu, p.stats.newton_iterations, p.stats.time_steps);
      }
    }
  }
}

void cross_section_table(const fitting::Rheology& r, bool quick, const std::vector<std::string>& methods) {
  const int ref_ny = quick ? 160 : 320, ref_nz = quick ? 40 : 80;
  std::printf("\nPaper cross-section (H = 40, W = 10, mu_w = 0.1 Coulomb, beta = 28 deg): errors against %d x %d\n",
              ref_ny, ref_nz);
  std::printf("(cvode rows: regularisation fixed at 1e-5, which is part of their error)\n");
  std::printf("%-7s %5s %4s %7s %9s %12s %12s %10s %10s %8s %8s %6s\n", "method", "ny", "nz", "stretch", "tolerance",
              "Q error", "u_s error", "wall [ms]", "cpu [ms]", "Newton", "steps", "levels");
  for (double stretching : {0.0, 0.5}) {
    continuum::Prediction ref =
        continuum::predict(scene_of(40.0, "coulomb", 0.1, ref_ny, ref_nz, 1e-8, "kinsol", stretching), r,
                           continuum::uniform_q6(r.disordered.q6));
    for (const std::string& method_name : methods) {
      const char* method = method_name.c_str();
      for (double tol : {1e-3, 1e-4, 1e-6}) {
        for (auto [ny, nz] : {std::pair{20, 6}, std::pair{40, 10}, std::pair{60, 16}, std::pair{80, 20}}) {
          const bool cvode = std::string(method) == "cvode";
          if (cvode && tol < 1e-4) continue;
          io::Scene s = scene_of(40.0, "coulomb", 0.1, ny, nz, tol, method, stretching);
          // CVODE alone does not get through ε ≲ 1e-6 in 2D (README): it stops at ε = 1e-5
          if (cvode) s.continuum.regularisation = 1e-5;
          continuum::Prediction p;
          Timing t;
          try {
            t = best_time([&] { p = continuum::predict(s, r, continuum::uniform_q6(r.disordered.q6)); });
          } catch (const Error& e) {
            std::printf("%-7s %5d %4d %7.1f %9.0e  failed: %s\n", method, ny, nz, stretching, tol, e.what());
            continue;
          }
          std::printf("%-7s %5d %4d %7.1f %9.0e %12.3e %12.3e %10.3f %10.3f %8ld %8ld %6d\n", method, ny, nz, stretching,
                      tol, std::abs(p.flow_rate - ref.flow_rate) / ref.flow_rate,
                      std::abs(p.surface_centre_velocity - ref.surface_centre_velocity) / ref.surface_centre_velocity,
                      1e3 * t.wall, 1e3 * t.cpu, p.stats.newton_iterations, p.stats.time_steps, p.stats.continuation_steps);
        }
      }
    }
  }
}

void order_field_table() {
  const double W = 10.0, length = 2.0, H = 60.0 * length;
  std::printf("\nOrder field (wall influence, l = 2, W = 10, H = 120): error = max|u - cosh(z/l)/cosh(W/2l)| at mid-height\n");
  std::printf("%5s %5s %12s %10s %10s\n", "ny", "nz", "error", "wall [ms]", "cpu [ms]");
  for (auto [ny, nz] : {std::pair{16, 8}, std::pair{32, 16}, std::pair{64, 32}, std::pair{128, 64}, std::pair{256, 128}}) {
    const continuum::CrossSectionGrid grid = continuum::make_grid(ny, nz, H, -0.5 * W, 0.5 * W, 0.0);
    fitting::OrderClosure unit;  // q_d = 0, q_w = 1: q6 is the wall influence u
    unit.q_wall = 1.0;
    unit.length_0 = length;
    io::SectionMap u;
    Timing t = best_time([&] { u = continuum::order_field(grid, unit, 0.0, {}); });
    double err = 0.0;
    const int j = ny / 2;
    for (int k = 0; k < nz; ++k)
      err = std::max(err, std::abs(u(j, k) - std::cosh(grid.z[k] / length) / std::cosh(0.5 * W / length)));
    std::printf("%5d %5d %12.3e %10.3f %10.3f\n", ny, nz, err, 1e3 * t.wall, 1e3 * t.cpu);
  }
}

void scene_alone_table(bool quick) {
  const fitting::RheologyFile file = fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/fitted_continuum.json");
  if (!file.order_closure) {
    std::printf("\n(the shipped fit has no order closure: no scene-alone table)\n");
    return;
  }
  io::Scene base = io::read_scene_file(GRANFLOW_SOURCE_DATA "/scenes/paper_b28_n4500_l10_mupw0.15.toml");
  const double mu_pw = base.channel.wall_friction;
  base.channel.wall_friction = fitting::continuum_wall_friction(file, mu_pw);
  const continuum::Q6Source q6 = continuum::q6_from_closure(*file.order_closure, mu_pw, file.source);
  auto at = [&](int ny, int nz) {
    io::Scene s = base;
    s.continuum.ny = ny;
    s.continuum.nz = nz;
    return s;
  };
  const int ref_ny = quick ? 128 : 256, ref_nz = quick ? 64 : 128;
  const continuum::Prediction ref = continuum::predict(at(ref_ny, ref_nz), file.rheology, q6);
  std::printf("\nFrom the scene alone (paper scene, mu_pw = 0.15, the shipped closure; H from the particle count): "
              "errors against %d x %d\n", ref_ny, ref_nz);
  std::printf("%5s %5s %12s %12s %10s %10s %12s\n", "ny", "nz", "Q error", "bed error", "wall [ms]", "cpu [ms]",
              "reduction");
  for (auto [ny, nz] : {std::pair{16, 8}, std::pair{32, 16}, std::pair{64, 32}, std::pair{96, 48}}) {
    continuum::Prediction p;
    Timing t = best_time([&] { p = continuum::predict(at(ny, nz), file.rheology, q6); });
    std::printf("%5d %5d %12.3e %12.3e %10.3f %10.3f %12s\n", ny, nz, std::abs(p.flow_rate - ref.flow_rate) / ref.flow_rate,
                std::abs(p.fixed_bed_height - ref.fixed_bed_height), 1e3 * t.wall, 1e3 * t.cpu,
                continuum::name_of(p.reduction));
  }
}

// The target of a closure prediction (under 200 ms): every shipped steady scene from its scene
// file alone with the shipped closure (the order field and the flow solved together), beside the
// same scene with its DEM q6 map given, at the scene's own grid.
void scene_alone_scenes_table() {
  const fitting::RheologyFile file = fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/fitted_continuum.json");
  if (!file.order_closure) return;
  std::printf("\nFrom the scene alone, every shipped steady scene (shipped fit and closure, the scene's own grid): "
              "the coupled solve beside the DEM's q6 map given\n");
  std::printf("%-38s %7s %12s %12s %7s %12s %12s\n", "scene", "grid", "closure [ms]", "cpu [ms]", "passes",
              "DEM map [ms]", "cpu [ms]");
  const pipeline::ShippedData data = pipeline::read_shipped_data(GRANFLOW_SOURCE_DATA);
  for (std::size_t i = 0; i < data.steady.size(); ++i) {
    const io::Profiles& profiles = *data.steady[i];
    const std::string name = std::filesystem::path(data.steady_paths[i]).stem().string();
    const io::Scene scene = fitting::continuum_scene(file, profiles.scene);
    const continuum::Q6Source closure =
        continuum::q6_from_closure(*file.order_closure, profiles.scene.channel.wall_friction, file.source);
    const continuum::Q6Source dem = continuum::q6_from_profile_map(profiles);
    const std::string grid = std::to_string(scene.continuum.ny) + "x" + std::to_string(scene.continuum.nz);
    try {
      continuum::Prediction p;
      const Timing alone = best_time([&] { p = continuum::predict(scene, file.rheology, closure); });
      const Timing given = best_time([&] { continuum::predict(scene, file.rheology, dem); });
      std::printf("%-38s %7s %12.1f %12.1f %7d %12.1f %12.1f\n", name.c_str(), grid.c_str(), 1e3 * alone.wall, 1e3 * alone.cpu,
                  p.order_passes, 1e3 * given.wall, 1e3 * given.cpu);
    } catch (const Error& e) {
      std::printf("%-38s %7s %s\n", name.c_str(), grid.c_str(), e.what());
    }
  }
}

void nonlocal_table(bool quick) {
  const fitting::RheologyFile file = fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/fitted_continuum.json");
  io::Scene base = io::read_scene_file(GRANFLOW_SOURCE_DATA "/scenes/paper_b28_n4500_l10_mupw0.15.toml");
  base.channel.wall_friction = fitting::continuum_wall_friction(file, base.channel.wall_friction);
  const continuum::Q6Source q6 = continuum::uniform_q6(0.5);
  auto at = [&](int ny, int nz, io::RheologyModel model) {
    io::Scene s = base;
    s.continuum.ny = ny;
    s.continuum.nz = nz;
    s.continuum.rheology = model;
    return s;
  };
  const int ref_ny = quick ? 128 : 192, ref_nz = quick ? 32 : 48;
  std::printf("\nNonlocal beside local (paper scene, mu_pw = 0.15, q6 = 0.5, A = 0.48): errors against %d x %d of "
              "each\n", ref_ny, ref_nz);
  std::printf("%-9s %5s %5s %12s %12s %10s %10s %6s\n", "rheology", "ny", "nz", "Q error", "bed error", "wall [ms]",
              "cpu [ms]", "iter.");
  for (io::RheologyModel model : {io::RheologyModel::local, io::RheologyModel::nonlocal}) {
    const continuum::Prediction ref = continuum::predict(at(ref_ny, ref_nz, model), file.rheology, q6);
    for (auto [ny, nz] : {std::pair{32, 8}, std::pair{64, 16}, std::pair{96, 24}}) {
      continuum::Prediction p;
      Timing t = best_time([&] { p = continuum::predict(at(ny, nz, model), file.rheology, q6); });
      std::printf("%-9s %5d %5d %12.3e %12.3e %10.3f %10.3f %6d\n", io::name_of(model), ny, nz,
                  std::abs(p.flow_rate - ref.flow_rate) / ref.flow_rate, std::abs(p.fixed_bed_height - ref.fixed_bed_height),
                  1e3 * t.wall, 1e3 * t.cpu, p.nonlocal_iterations);
    }
  }
}

// The coupling of the fluidity with the flow: the fixed point against one Newton system in (u, Δ)
// (nonlocal_newton.hpp), each shipped training scene with its own q6 map and the shipped fit.
void nonlocal_solver_table() {
  const fitting::RheologyFile file = fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/fitted_continuum.json");
  std::printf("\nNonlocal coupling, fixed point against one Newton system (shipped fit, A from the file, each scene's "
              "own q6 map)\n");
  std::printf("%-32s %-12s %10s %10s %8s %12s\n", "scene", "solver", "wall [ms]", "cpu [ms]", "iter.", "Q");
  for (const char* name : {"paper_b28_n4500_l10_mupw0.0001", "paper_b28_n4500_l10_mupw0.15"}) {
    const std::string profiles = std::string(GRANFLOW_SOURCE_DATA "/profiles/") + name + ".h5";
    io::Scene scene = io::read_scene_file(std::string(GRANFLOW_SOURCE_DATA "/scenes/") + name + ".toml");
    scene.continuum.rheology = io::RheologyModel::nonlocal;
    scene = fitting::continuum_scene(file, scene);
    const continuum::Q6Source q6 = continuum::q6_from_profiles(profiles);
    for (io::NonlocalSolver solver : {io::NonlocalSolver::fixed_point, io::NonlocalSolver::newton}) {
      scene.continuum.nonlocal_solver = solver;
      continuum::Prediction p;
      try {
        Timing t = best_time([&] { p = continuum::predict(scene, file.rheology, q6); });
        std::printf("%-32s %-12s %10.1f %10.1f %8d %12.6g\n", name, io::name_of(solver), 1e3 * t.wall, 1e3 * t.cpu,
                    p.nonlocal_iterations, p.flow_rate);
      } catch (const Error& e) {
        std::printf("%-32s %-12s %s\n", name, io::name_of(solver), e.what());
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::vector<std::string> methods = {"kinsol", "cvode"};
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[a], "--methods") == 0 && a + 1 < argc) {
      methods.clear();
      std::stringstream list(argv[++a]);
      for (std::string m; std::getline(list, m, ',');) methods.push_back(m);
    } else {
      std::fprintf(stderr, "usage: continuum_bench [--quick] [--methods kinsol,cvode]\n");
      return 64;
    }
  }
  fitting::Rheology r = table_one();
  bagnold_table(r, quick, methods);
  cross_section_table(r, quick, methods);
  order_field_table();
  scene_alone_table(quick);
  scene_alone_scenes_table();
  nonlocal_table(quick);
  nonlocal_solver_table();
  return 0;
}
