#pragma once
// Inputs the hostile-input tests share: a small scene the continuum solves in milliseconds, the
// shipped rheology, and a shell-quoted form of a path.
#include <fstream>
#include <string>

namespace granflow::testing {

inline const std::string kTable1 = GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json";

inline std::string small_scene(const std::string& path, const std::string& extra = "") {
  std::ofstream(path) << "[particles]\ncount = 4000\n[continuum]\nny = 8\nnz = 4\n" << extra;
  return path;
}

inline std::string quoted(const std::string& path) { return "'" + path + "'"; }

inline std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace granflow::testing
