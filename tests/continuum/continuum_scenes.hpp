#pragma once
// Scenes and rheologies shared by the continuum tests.
#include <string>

#include "granflow/continuum/prediction.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::testing {

// The paper's Table I (data/rheology/mandal_khakhar_table1.json).
inline fitting::Rheology table_one() {
  return fitting::read_rheology_file(GRANFLOW_SOURCE_DATA "/rheology/mandal_khakhar_table1.json").rheology;
}

// A channel of given height at β, walls as given; the paper's base case otherwise.
inline io::Scene channel_scene(double height, double beta_deg, const std::string& walls, double mu_w, int ny, int nz,
                               double tolerance = 1e-8) {
  io::Scene s;
  s.channel.inclination_deg = beta_deg;
  s.channel.wall_friction = mu_w;
  s.continuum.height = height;
  s.continuum.wall_condition = io::choice_named<io::WallCondition>(walls);
  s.continuum.ny = ny;
  s.continuum.nz = nz;
  s.continuum.tolerance = tolerance;
  return s;
}

}  // namespace granflow::testing
