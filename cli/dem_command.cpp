// granflow dem SCENE.toml -o PROFILES.h5: simulate the channel and write coarse-grained profiles.
#include "commands.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::cli {
namespace {

struct DemOptions {
  std::string scene_path;
  std::string output_path;
  int threads = 0;
  bool resume = false;
  double snapshot_every = 0.0;
};

void run_dem(const DemOptions& options, const Invocation&) {
  io::Scene scene = io::read_scene_file(options.scene_path);
  (void)scene;
  throw Error("dem: the DEM engine is not built yet (issue #3); " + options.output_path + " was not written",
              ErrorKind::not_available);
}

}  // namespace

void add_dem_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<DemOptions>();
  CLI::App* dem = app.add_subcommand("dem", "Simulate the channel scene with DEM and write coarse-grained profiles");
  dem->add_option("scene", options->scene_path, "Scene file (TOML)")->required();
  dem->add_option("-o,--output", options->output_path, "Profiles file to write (HDF5)")->required();
  dem->add_option("--threads", options->threads, "OpenMP threads (0: all cores)");
  dem->add_flag("--resume", options->resume, "Resume from the checkpoint beside the output");
  dem->add_option("--snapshots", options->snapshot_every, "Write a particle snapshot every this many time units");
  dem->callback([options, invocation] { run_dem(*options, invocation); });
}

}  // namespace granflow::cli
