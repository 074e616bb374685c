#include "granflow/io/provenance.hpp"

#include <ctime>

namespace granflow::io {

Provenance make_provenance(int argc, const char* const* argv) {
  Provenance p;
  p.version = granflow_version();
  for (int i = 0; i < argc; ++i) {
    std::string arg = argv[i];
    bool quote = arg.empty() || arg.find_first_of(" \t\"'$") != std::string::npos;
    if (i > 0) p.command_line.push_back(' ');
    if (quote) p.command_line.append("'").append(arg).append("'");
    else p.command_line.append(arg);
  }
  std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  p.created = stamp;
  return p;
}

}  // namespace granflow::io
