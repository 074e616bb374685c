#include "granflow/dem/run_state.hpp"

#include <cstdio>

#include "granflow/io/error.hpp"

namespace granflow::dem {

std::string run_stage_name(RunStage stage) {
  switch (stage) {
    case RunStage::settling: return "settling";
    case RunStage::transient: return "transient";
    case RunStage::measuring: return "measuring";
    case RunStage::done: return "done";
  }
  return "";
}

RunStage parse_run_stage(const std::string& name, const std::string& where) {
  for (const RunStage stage : {RunStage::settling, RunStage::transient, RunStage::measuring, RunStage::done})
    if (name == run_stage_name(stage)) return stage;
  throw Error(where + ": unknown run stage '" + name + "'");
}

RunLabels RunState::labels() const {
  auto num = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  return {{"stage", run_stage_name(stage)},
          {"tilt_time", num(tilt_time)},
          {"steady_time", num(steady_time)},
          {"next_set", std::to_string(next_set)},
          {"set_start", num(set_start)},
          {"q6_cutoff", num(setup.q6_cutoff)},
          {"q6_cutoff_source", setup.q6_cutoff_source},
          {"bin_height", num(setup.bin_height)},
          {"measure_wall_seconds", num(measure_wall_seconds)},
          {"measure_particle_steps", num(measure_particle_steps)},
          {"wall_seconds", num(wall_seconds)}};
}

RunState RunState::from(const RunLabels& l, const std::string& path) {
  auto get = [&](const char* key) {
    auto it = l.find(key);
    if (it == l.end()) throw Error(path + ": checkpoint has no run label '" + key + "' (not a granflow dem run?)");
    return it->second;
  };
  RunState s;
  s.stage = parse_run_stage(get("stage"), path);
  s.tilt_time = std::stod(get("tilt_time"));
  s.steady_time = std::stod(get("steady_time"));
  s.next_set = std::stoul(get("next_set"));
  s.set_start = std::stod(get("set_start"));
  s.setup.q6_cutoff = std::stod(get("q6_cutoff"));
  s.setup.q6_cutoff_source = get("q6_cutoff_source");
  s.setup.bin_height = std::stod(get("bin_height"));
  s.measure_wall_seconds = std::stod(get("measure_wall_seconds"));
  s.measure_particle_steps = std::stod(get("measure_particle_steps"));
  // Checkpoints written before granflow kept the wall time do not know it.
  s.wall_seconds = l.count("wall_seconds") ? std::stod(l.at("wall_seconds")) : NAN;
  return s;
}

}  // namespace granflow::dem
