#include "granflow/dem/lammps_stages.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <fcntl.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "granflow/dem/lammps_deck.hpp"
#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

namespace fs = std::filesystem;

std::string on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream folders(path ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    const fs::path candidate = fs::path(folder.empty() ? "." : folder) / name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

}  // namespace

LammpsInstallation find_lammps(int ranks) {
  LammpsInstallation found{on_path("lmp"), on_path("mpirun")};
  if (found.lmp.empty() || (ranks > 1 && found.mpirun.empty()))
    throw Error(std::string("dem --engine lammps: ") + (found.lmp.empty() ? "lmp" : "mpirun") +
                    " is not installed (make deps-lammps installs LAMMPS and Open MPI; --deck-only writes the deck "
                    "without running it)",
                ErrorKind::not_available);
  return found;
}

std::string LammpsStages::run(const std::string& name, const LammpsVariables& vars) const {
  std::vector<std::string> args;
  if (ranks_ > 1) {
    args = {lammps_.mpirun, "-np", std::to_string(ranks_)};
    if (geteuid() == 0) args.push_back("--allow-run-as-root");  // Open MPI refuses root otherwise
  }
  args.push_back(lammps_.lmp);
  for (const char* a : {"-in", kLammpsDeckFile, "-screen", "none", "-nocite", "-log"}) args.push_back(a);
  args.push_back(name + ".log");
  for (const auto& [k, v] : vars) args.insert(args.end(), {"-var", k, v});
  const std::string out = (fs::path(folder_) / (name + ".out")).string();
  const int fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw Error(out + ": cannot write", ErrorKind::internal);
  const pid_t pid = fork();
  if (pid < 0) throw Error("lammps: cannot start " + lammps_.lmp, ErrorKind::internal);
  if (pid == 0) {
    if (chdir(folder_.c_str()) != 0) _exit(127);
    dup2(fd, STDOUT_FILENO), dup2(fd, STDERR_FILENO), close(fd);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fd);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string log = (fs::path(folder_) / (name + ".log")).string();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string reason = "exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    for (const std::string& file : {log, out}) {
      std::ifstream in(file);
      std::string line;
      while (std::getline(in, line))
        if (line.rfind("ERROR", 0) == 0) reason = line;
    }
    throw Error(log + ": LAMMPS stage '" + name + "' failed: " + reason, ErrorKind::internal);
  }
  return log;
}

LoopTimes read_loop_times(const std::string& log) {
  LoopTimes t;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    double seconds = 0.0;
    int procs = 0;
    long long steps = 0;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %lld steps", &seconds, &procs, &steps) == 3) {
      t.seconds.push_back(seconds);
      t.steps.push_back(steps);
    }
  }
  return t;
}

std::string lammps_version(const std::string& log) {
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  return line;  // "LAMMPS (29 Sep 2021 - Update 2)"
}

}  // namespace granflow::dem
