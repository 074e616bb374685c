#include "granflow/dem/flow_history.hpp"

namespace granflow::dem {

void FlowHistory::add(const FlowObservation& o) {
  time.push_back(o.time);
  kinetic_energy.push_back(o.kinetic_energy);
  flow_velocity.push_back(o.flow_velocity);
}

void FlowHistory::save(io::Hdf5Writer& out) const {
  if (time.empty()) return;
  out.write("/history/time", time);
  out.write("/history/kinetic_energy", kinetic_energy);
  out.write("/history/flow_velocity", flow_velocity);
}

void FlowHistory::load(const io::Hdf5Reader& in) {
  if (!in.has("/history/time")) return;
  time = in.read_doubles("/history/time");
  kinetic_energy = in.read_doubles("/history/kinetic_energy");
  flow_velocity = in.read_doubles("/history/flow_velocity");
}

std::map<std::string, Eigen::VectorXd> FlowHistory::series() const {
  if (time.empty()) return {};
  auto vector = [](const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size())).eval();
  };
  return {{"time", vector(time)}, {"kinetic_energy", vector(kinetic_energy)}, {"flow_velocity", vector(flow_velocity)}};
}

}  // namespace granflow::dem
