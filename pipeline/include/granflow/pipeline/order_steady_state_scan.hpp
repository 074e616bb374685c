#pragma once
// The steady states of order and flow of one scene over a range of inclinations
// (continuum/order_steady_states.hpp): at each β the scene is predicted from its scene file alone
// with a rheology file's stress_ratio order closure, from the bulk ordered and the bulk disordered
// throughout, and the two are one steady state or two. Where a start does not settle (the edge of
// a band of two, where one branch ends) the row says so.
#include <optional>
#include <string>
#include <vector>

#include "granflow/continuum/order_steady_states.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::pipeline {

struct SteadyStateRow {
  double inclination_deg = 0.0;
  std::optional<continuum::OrderSteadyStates> states;  // empty: a start did not settle
  std::string failure;                                 // why
};

// particle_scene: a DEM scene (its μpw scaled by the file's wall ratio as for a prediction).
// Throws granflow::Error(bad_input) unless the file has a stress_ratio order closure.
std::vector<SteadyStateRow> scan_inclination(const io::Scene& particle_scene, const fitting::RheologyFile& file,
                                             const std::vector<double>& inclinations_deg);

// The rows as a markdown table: β, one or two, the flow rate from each start.
std::string steady_state_table(const std::vector<SteadyStateRow>& rows);

}  // namespace granflow::pipeline
