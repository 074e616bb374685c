#include "granflow/dem/lammps_run.hpp"

#include <filesystem>
#include <fstream>

#include "granflow/dem/lammps_deck.hpp"
#include "granflow/dem/lammps_engine.hpp"
#include "granflow/dem/run_schedule.hpp"
#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

namespace fs = std::filesystem;

LammpsSchedule schedule_of(const io::Scene& scene, double observation_interval) {
  LammpsSchedule s;
  s.observation_interval = observation_interval;
  s.transient_time = scene.run.settle_time;
  return s;
}

}  // namespace

void write_lammps_work_folder(const io::Scene& scene, const Simulation& initial, const std::string& folder, int ranks) {
  fs::create_directories(fs::path(folder) / kLammpsDumpFolder);
  write_lammps_data((fs::path(folder) / kLammpsDataFile).string(), initial);
  const LammpsSchedule schedule = schedule_of(scene, LammpsRunOptions{}.observation_interval);
  const auto write = [&](const char* name, const std::string& text) {
    std::ofstream out(fs::path(folder) / name);
    out << text;
    if (!out.flush()) throw Error((fs::path(folder) / name).string() + ": cannot write");
  };
  write(kLammpsDeckFile, lammps_deck(scene, schedule));
  write(kLammpsRunScript, lammps_run_script(scene, schedule, ranks));
  fs::permissions(fs::path(folder) / kLammpsRunScript, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  write(kLammpsSceneFile, io::scene_to_toml(scene));
}

void write_lammps_work_folder(const io::Scene& scene, const std::string& folder, int ranks) {
  write_lammps_work_folder(scene, Simulation::channel(scene, 1), folder, ranks);
}

io::Profiles run_lammps_profiles(const io::Scene& scene, const LammpsRunOptions& options) {
  ScheduleOptions schedule;
  schedule.steady = options.steady;
  schedule.provenance = options.provenance;
  LammpsEngine engine(scene, options);
  RunRecord run;
  return run_schedule(scene, engine, run, schedule);
}

}  // namespace granflow::dem
