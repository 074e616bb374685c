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
  // One read of the whole file where its size is known; a stream copy otherwise (a FIFO).
  std::string text;
  in.seekg(0, std::ios::end);
  if (const std::streamoff size = in.tellg(); size >= 0) {
    text.resize(static_cast<std::size_t>(size));
    in.seekg(0, std::ios::beg);
    in.read(text.data(), static_cast<std::streamsize>(size));
  } else {
    in.clear();
    std::stringstream copy;
    copy << in.rdbuf();
    text = copy.str();
  }
  if (in.bad()) throw Error(path + ": cannot read " + what + " (" + std::strerror(errno) + ")");
  return text;
}

}  // namespace granflow::io
