#include "granflow/io/stale_temporaries.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <filesystem>

namespace granflow::io {
namespace {

namespace fs = std::filesystem;

fs::path folder_of(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

}  // namespace

std::string temporary_path_for(const std::string& target) {
  const fs::path path(target);
  return (folder_of(path) / ("." + path.filename().string() + ".tmp." + std::to_string(getpid()))).string();
}

void remove_stale_temporaries(const std::string& target) {
  const fs::path path(target);
  const std::string prefix = "." + path.filename().string() + ".tmp.";
  std::error_code error;
  fs::directory_iterator entries(folder_of(path), error);
  if (error) return;  // the folder check reports a missing or unreadable folder
  for (const fs::directory_entry& entry : entries) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    long pid = 0;
    const char* digits = name.data() + prefix.size();
    const auto [end, status] = std::from_chars(digits, name.data() + name.size(), pid);
    if (status != std::errc() || end != name.data() + name.size() || pid <= 0) continue;
    if (pid == getpid() || kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    if (fs::remove(entry.path(), error))
      std::fprintf(stderr, "granflow: removed %s, the temporary of an interrupted earlier write (process %ld)\n",
                   entry.path().c_str(), pid);
  }
}

}  // namespace granflow::io
