// granflow: DEM of dense granular channel flow -> fitted q6-weighted mu(I), phi(I) rheology ->
// continuum prediction of the cross-section flow. See README.md and docs/cli.md.
#include <filesystem>
#include <iostream>
#include <new>
#include <string>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "granflow/io/interrupt.hpp"
#include "granflow/io/provenance.hpp"

namespace {

// The command line, for a failure no granflow check foresaw: it names the inputs.
std::string command_line(int argc, char** argv) {
  std::string text = "granflow";
  for (int k = 1; k < argc; ++k) text.append(" ").append(argv[k]);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace granflow::cli;
  granflow::io::install_interrupt_handlers();
  CLI::App app{"granflow: dense granular flow in inclined channels, from DEM to a continuum prediction.\n"
               "  dem       simulate the channel and write coarse-grained profiles (HDF5)\n"
               "  profiles  coarse-grain LAMMPS dumps into profiles (HDF5)\n"
               "  fit       fit the ordered and disordered mu(I), phi(I) rheology (JSON)\n"
               "  predict   solve the continuum cross-section flow (HDF5 field)\n"
               "  validate  compare a prediction with DEM profiles\n"
               "  plot      figures (PNG, gnuplot)\n"
               "  demo      the whole pipeline on the shipped data",
               "granflow"};
  app.set_version_flag("--version", granflow::io::granflow_version());
  app.require_subcommand(1);
  Invocation invocation{argc, argv};
  add_dem_command(app, invocation);
  add_profiles_command(app, invocation);
  add_status_command(app, invocation);
  add_average_command(app, invocation);
  add_remeasure_command(app, invocation);
  add_fit_command(app, invocation);
  add_predict_command(app, invocation);
  add_validate_command(app, invocation);
  add_plot_command(app, invocation);
  add_demo_command(app, invocation);
  if (argc > 1 && argv[1][0] != '-' && app.get_subcommands([&](CLI::App* c) { return c->get_name() == argv[1]; }).empty()) {
    std::cerr << "granflow: unknown command '" << argv[1]
              << "' (commands: dem, profiles, fit, predict, validate, plot, demo; see granflow --help)\n";
    return kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e, std::cout, std::cerr);
    return kExitUsage;
  } catch (const granflow::io::Interrupted& e) {
    std::cerr << "granflow: " << e.what() << "\n";
    return 128 + e.signal();
  } catch (const granflow::Error& e) {
    std::cerr << "granflow: " << e.what() << "\n";
    return exit_code(e.kind());
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "granflow: " << e.path1().string() << ": " << e.code().message() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "granflow: out of memory in `" << command_line(argc, argv) << "`\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "granflow: internal error in `" << command_line(argc, argv) << "`: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}
