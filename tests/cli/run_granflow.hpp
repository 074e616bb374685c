#pragma once
// Runs the granflow binary of this build (GRANFLOW_BINARY) as a user would, for the end-to-end
// CLI tests: exit code and what it printed.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace granflow::testing {

struct Result {
  int exit_code;
  std::string output;  // stdout, and stderr unless left out
};

// `granflow ARGUMENTS` in the shell, from `folder` if given.
inline Result run_granflow(const std::string& arguments, bool with_stderr = true, const std::string& folder = "") {
  std::string command = (folder.empty() ? "" : "cd '" + folder + "' && ") + std::string(GRANFLOW_BINARY) + " " +
                        arguments + (with_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

}  // namespace granflow::testing
