// granflow fit PROFILES.h5... -o RHEOLOGY.json: fit ordered and disordered mu(I), phi(I).
#include "commands.hpp"
#include "granflow/io/error.hpp"

namespace granflow::cli {
namespace {

struct FitOptions {
  std::vector<std::string> inputs;
  std::string output_path;
};

void run_fit(const FitOptions& options, const Invocation&) {
  throw Error("fit: the rheology fit is not built yet (issue #5); " + options.output_path + " was not written",
              ErrorKind::not_available);
}

}  // namespace

void add_fit_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<FitOptions>();
  CLI::App* fit = app.add_subcommand("fit", "Fit the mu(I) and phi(I) rheology of the ordered and disordered regions");
  fit->add_option("profiles", options->inputs, "Profiles files (HDF5) or CSV files (I,mu,phi,q6[,mu_std,phi_std])")
      ->required();
  fit->add_option("-o,--output", options->output_path, "Rheology file to write (JSON)")->required();
  fit->callback([options, invocation] { run_fit(*options, invocation); });
}

}  // namespace granflow::cli
