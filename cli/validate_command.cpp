// granflow validate PROFILES.h5 --rheology RHEOLOGY.json [--json] [--max-error X]
#include "commands.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::cli {
namespace {

struct ValidateOptions {
  std::string profiles_path;
  std::string rheology_path;
  bool json = false;
  double max_error = 0.0;
};

void run_validate(const ValidateOptions& options, const Invocation&) {
  io::Profiles profiles = io::read_profiles(options.profiles_path);
  fitting::RheologyFile rheology = fitting::read_rheology_file(options.rheology_path);
  (void)profiles;
  (void)rheology;
  throw Error("validate: DEM-vs-continuum validation is not built yet (issue #7)", ErrorKind::not_available);
}

}  // namespace

void add_validate_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* validate = app.add_subcommand("validate", "Predict a profile's own scene and compare with its DEM data");
  validate->add_option("profiles", options->profiles_path, "Profiles file (HDF5)")->required();
  validate->add_option("--rheology", options->rheology_path, "Rheology file (JSON)")->required();
  validate->add_flag("--json", options->json, "Print one JSON object instead of a table");
  validate->add_option("--max-error", options->max_error, "Exit non-zero if the cross-section vx error exceeds this");
  validate->callback([options, invocation] { run_validate(*options, invocation); });
}

}  // namespace granflow::cli
