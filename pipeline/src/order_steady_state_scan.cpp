#include "granflow/pipeline/order_steady_state_scan.hpp"

#include <cstdio>

#include "granflow/continuum/q6_map.hpp"
#include "granflow/io/error.hpp"

namespace granflow::pipeline {

std::vector<SteadyStateRow> scan_inclination(const io::Scene& particle_scene, const fitting::RheologyFile& file,
                                             const std::vector<double>& inclinations_deg) {
  if (!file.order_closure || file.order_closure->form != fitting::OrderClosureForm::stress_ratio)
    throw Error(file.source + ": the steady states of order and flow need a stress_ratio order closure",
                ErrorKind::bad_input);
  const continuum::Q6Source q6 =
      continuum::q6_from_closure(*file.order_closure, particle_scene.channel.wall_friction, file.source);
  std::vector<SteadyStateRow> rows;
  for (double beta : inclinations_deg) {
    io::Scene scene = fitting::continuum_scene(file, particle_scene);
    scene.channel.inclination_deg = beta;
    SteadyStateRow row{beta, std::nullopt, {}};
    try {
      row.states = continuum::order_steady_states(scene, file.rheology, q6);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::no_solution) throw;
      row.failure = e.what();
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string steady_state_table(const std::vector<SteadyStateRow>& rows) {
  std::string out = "| β | steady states | flow rate from the ordered / disordered start |\n|---|---|---|\n";
  char line[256];
  for (const SteadyStateRow& r : rows) {
    if (!r.states) {
      std::snprintf(line, sizeof line, "| %.2f° | a start does not settle | – |\n", r.inclination_deg);
    } else {
      const continuum::OrderSteadyStates& s = *r.states;
      std::snprintf(line, sizeof line, "| %.2f° | %s | %.0f / %.0f |\n", r.inclination_deg, s.two ? "two" : "one",
                    s.from_ordered.flow_rate, s.from_disordered.flow_rate);
    }
    out += line;
  }
  return out;
}

}  // namespace granflow::pipeline
