// granflow profiles DUMP... --scene SCENE.toml -o PROFILES.h5: coarse-grain LAMMPS dumps made
// elsewhere (e.g. by the run script of `granflow dem --engine lammps --deck-only` on a cluster)
// into the profiles file, with the measurement code of the native engine
// (dem/lammps_profiles.hpp: the first frame fixes bins and q6 cut-off, later frames are samples
// split into the scene's sets by time).
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "granflow/dem/lammps_profiles.hpp"
#include "granflow/io/output_path.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/io/provenance.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::cli {
namespace {

struct ProfilesOptions {
  std::vector<std::string> dumps;
  std::string scene_path;
  std::string output_path;
};

void run_profiles_command(const ProfilesOptions& options, const Invocation& invocation) {
  std::vector<std::string> inputs = options.dumps;
  inputs.push_back(options.scene_path);
  io::check_output_file(options.output_path, inputs);
  const io::Scene scene = io::read_scene_file(options.scene_path);
  dem::LammpsDumpMeasurement measurement(scene);
  measurement.add_dumps(options.dumps);
  io::Profiles profiles = measurement.finish();
  profiles.provenance = io::make_provenance(invocation.argc, invocation.argv);
  io::write_profiles(options.output_path, profiles);
  std::printf("granflow profiles: wrote %s: %zu dump files, %zu x %zu bins, %lld sets of %g\n",
              options.output_path.c_str(), options.dumps.size(), profiles.ny(), profiles.nz(),
              static_cast<long long>(scene.run.sets), scene.run.set_time);
}

}  // namespace

void add_profiles_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<ProfilesOptions>();
  CLI::App* cmd = app.add_subcommand("profiles", "Coarse-grain LAMMPS dumps of a scene into a profiles file");
  cmd->add_option("dumps", options->dumps,
                  "LAMMPS text dumps: particles (dump custom) and contacts (dump local) as the deck of "
                  "`granflow dem --engine lammps --deck-only` writes them")
      ->required();
  cmd->add_option("--scene", options->scene_path, "The scene the dumps are of (TOML)")->required();
  cmd->add_option("-o,--output", options->output_path, "Profiles file to write (HDF5)")->required();
  cmd->callback([options, invocation] { run_profiles_command(*options, invocation); });
}

}  // namespace granflow::cli
