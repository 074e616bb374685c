#include "granflow/io/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "granflow/io/error.hpp"

namespace granflow::io {

std::string read_text_file(const std::string& path, const std::string& what) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw Error(path + ": is a folder, not a " + what);
  std::ifstream in(path, std::ios::binary);
  // A missing file needs no reason; any other failure (permissions, a device) says why.
  if (!in) throw Error(path + ": cannot open " + what + (errno == ENOENT ? "" : " (" + std::string(std::strerror(errno)) + ")"));
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error(path + ": cannot read " + what + " (" + std::strerror(errno) + ")");
  return text.str();
}

}  // namespace granflow::io
