// granflow average CHECKPOINT.h5 --sets FIRST-LAST -o PROFILES.h5: the profiles of chosen
// averaging sets of a `granflow dem` run (dem/chosen_sets.hpp), e.g. the ordered sets of a run
// that ordered during its measurement. Sets count from 1, both ends included.
#include <cstdio>
#include <regex>
#include <string>

#include "commands.hpp"
#include "granflow/dem/chosen_sets.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/output_path.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/io/provenance.hpp"

namespace granflow::cli {
namespace {

struct AverageOptions {
  std::string checkpoint_path;
  std::string sets;
  std::string output_path;
};

struct SetRange {
  std::size_t first = 0, last = 0;
};

// "FIRST-LAST" or one set "K", positive integers.
SetRange parse_set_range(const std::string& text) {
  static const std::regex form(R"(^\s*([0-9]{1,9})\s*(?:-\s*([0-9]{1,9}))?\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    throw Error("--sets must be FIRST-LAST or K, sets counted from 1 (got \"" + text + "\")", ErrorKind::bad_input);
  const std::size_t first = std::stoul(m[1].str());
  return {first, m[2].matched ? std::stoul(m[2].str()) : first};
}

void run_average(const AverageOptions& options, const Invocation& invocation) {
  const SetRange range = parse_set_range(options.sets);
  io::check_output_file(options.output_path, {options.checkpoint_path});
  const io::Profiles p = dem::profiles_of_sets(options.checkpoint_path, range.first, range.last,
                                               io::make_provenance(invocation.argc, invocation.argv));
  io::write_profiles(options.output_path, p);
  std::printf("granflow average: wrote %s: sets %zu-%zu of %s (%zu x %zu bins), flow rate over the sets %+.1f%%\n",
              options.output_path.c_str(), range.first, range.last, options.checkpoint_path.c_str(), p.ny(), p.nz(),
              100.0 * p.measured("set_flow_rate_change", 0.0));
}

}  // namespace

void add_average_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<AverageOptions>();
  CLI::App* cmd =
      app.add_subcommand("average", "Average chosen measurement sets of a granflow dem run's checkpoint into a profiles file");
  cmd->add_option("checkpoint", options->checkpoint_path, "Checkpoint of the run (PROFILES.h5.checkpoint.h5)")->required();
  cmd->add_option("--sets", options->sets, "The sets to average, FIRST-LAST (from 1, both included) or K")->required();
  cmd->add_option("-o,--output", options->output_path, "Profiles file to write (HDF5)")->required();
  cmd->callback([options, invocation] { run_average(*options, invocation); });
}

}  // namespace granflow::cli
