#pragma once
// One function per subcommand registers its options and its action on the granflow app. Each
// lives in its own file (dem_command.cpp, ...); the action throws granflow::Error on failure.
#include <CLI/CLI.hpp>

namespace granflow::cli {

// The process's command line, for the provenance of every file a command writes.
struct Invocation {
  int argc;
  const char* const* argv;
};

void add_dem_command(CLI::App& app, const Invocation& invocation);
void add_fit_command(CLI::App& app, const Invocation& invocation);
void add_predict_command(CLI::App& app, const Invocation& invocation);
void add_validate_command(CLI::App& app, const Invocation& invocation);
void add_plot_command(CLI::App& app, const Invocation& invocation);
void add_demo_command(CLI::App& app, const Invocation& invocation);
void add_profiles_command(CLI::App& app, const Invocation& invocation);
void add_status_command(CLI::App& app, const Invocation& invocation);
void add_average_command(CLI::App& app, const Invocation& invocation);
void add_remeasure_command(CLI::App& app, const Invocation& invocation);

}  // namespace granflow::cli
