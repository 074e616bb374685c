// granflow demo: the whole pipeline on the shipped data, with no arguments.
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/error.hpp"

namespace granflow::cli {
namespace {

// Where the shipped data live: GRANFLOW_DATA if set, else the source tree's data/.
std::filesystem::path data_folder() {
  if (const char* env = std::getenv("GRANFLOW_DATA")) return env;
  return GRANFLOW_SOURCE_DATA;
}

void run_demo() {
  std::filesystem::path data = data_folder();
  fitting::RheologyFile paper = fitting::read_rheology_file((data / "rheology/mandal_khakhar_table1.json").string());
  const auto& d = paper.rheology.disordered;
  const auto& o = paper.rheology.ordered;
  std::cout << "granflow demo — pipeline status\n"
            << "  shipped rheology (Mandal & Khakhar Table I): disordered mu_s " << d.mu_s << " mu_m " << d.mu_m
            << " I0 " << d.I0 << " | ordered mu_s " << o.mu_s << " mu_m " << o.mu_m << " I0 " << o.I0 << "\n"
            << "  dem       not built yet (issues #3, #4)\n"
            << "  fit       not built yet (issue #5)\n"
            << "  predict   not built yet (issue #6)\n"
            << "  validate  not built yet (issue #7)\n";
}

}  // namespace

void add_demo_command(CLI::App& app, const Invocation&) {
  CLI::App* demo = app.add_subcommand("demo", "Run the whole pipeline on the shipped data (no arguments)");
  demo->callback([] { run_demo(); });
}

}  // namespace granflow::cli
