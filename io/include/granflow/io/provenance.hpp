#pragma once
// Where an output came from: recorded in /provenance of every granflow file.
#include <string>

namespace granflow::io {

struct Provenance {
  std::string version;             // granflow version and git commit
  std::string command_line;        // the exact command that made the file
  double wall_time_seconds = 0.0;  // wall time of the whole command
  int threads = 1;
  double particle_steps_per_second = 0.0;  // DEM throughput over the measurement windows (0 if none)
  std::string created;             // UTC time stamp, ISO 8601
};

// The version compiled into this build.
std::string granflow_version();
// A provenance with version, the current UTC time and the command line joined from argv.
Provenance make_provenance(int argc, const char* const* argv);

}  // namespace granflow::io
