// granflow predict SCENE.toml --rheology RHEOLOGY.json [--q6 VALUE|PROFILES.h5] -o FIELD.h5
#include "commands.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::cli {
namespace {

struct PredictOptions {
  std::string scene_path;
  std::string rheology_path;
  std::string q6;
  std::string output_path;
};

void run_predict(const PredictOptions& options, const Invocation&) {
  io::Scene scene = io::read_scene_file(options.scene_path);
  fitting::RheologyFile rheology = fitting::read_rheology_file(options.rheology_path);
  (void)scene;
  (void)rheology;
  throw Error("predict: the continuum solver is not built yet (issue #6); " + options.output_path +
                  " was not written",
              ErrorKind::not_available);
}

}  // namespace

void add_predict_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<PredictOptions>();
  CLI::App* predict = app.add_subcommand("predict", "Solve the continuum cross-section flow of a scene");
  predict->add_option("scene", options->scene_path, "Scene file (TOML)")->required();
  predict->add_option("--rheology", options->rheology_path, "Rheology file (JSON)")->required();
  predict->add_option("--q6", options->q6, "Order: a number (uniform) or a profiles file (its q6 map); default disordered");
  predict->add_option("-o,--output", options->output_path, "Field file to write (HDF5)")->required();
  predict->callback([options, invocation] { run_predict(*options, invocation); });
}

}  // namespace granflow::cli
