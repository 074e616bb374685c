// granflow plot: figures of profiles, fits and predictions (PNG through gnuplot).
#include "commands.hpp"
#include "granflow/io/error.hpp"

namespace granflow::cli {

void add_plot_command(CLI::App& app, const Invocation&) {
  CLI::App* plot = app.add_subcommand("plot", "Draw figures of profiles, fits and predictions (PNG)");
  plot->callback([] { throw Error("plot: figures are not built yet (issue #7)", ErrorKind::not_available); });
}

}  // namespace granflow::cli
