#include "granflow/io/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "granflow/io/error.hpp"

namespace granflow::io {

void write_atomically(const std::string& target, const std::function<void(const std::string&)>& write) {
  namespace fs = std::filesystem;
  fs::path path(target);
  fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(folder)) throw Error(target + ": folder " + folder.string() + " does not exist");
  std::string name = ".";
  name.append(path.filename().string()).append(".tmp.").append(std::to_string(getpid()));
  std::string temporary = (folder / name).string();
  try {
    write(temporary);
  } catch (...) {
    std::remove(temporary.c_str());
    throw;
  }
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw Error(target + ": cannot write (" + reason + ")");
  }
}

}  // namespace granflow::io
