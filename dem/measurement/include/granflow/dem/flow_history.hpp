#pragma once
// A run's time series from the tilt on — kinetic energy per particle and mass-averaged vx, the two
// signals of the steady-state test — kept in the checkpoint and written to the profiles file's
// /history, so that a reader can see for themselves whether and when the flow became steady.
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "granflow/dem/steady_state.hpp"
#include "granflow/io/hdf5_file.hpp"

namespace granflow::dem {

struct FlowHistory {
  std::vector<double> time, kinetic_energy, flow_velocity;

  void add(const FlowObservation& o);
  void save(io::Hdf5Writer& out) const;  // /history/...; nothing when empty
  void load(const io::Hdf5Reader& in);   // absent (an older checkpoint): stays empty
  std::map<std::string, Eigen::VectorXd> series() const;  // for io::Profiles::history
};

}  // namespace granflow::dem
