#pragma once
// The profiles file: coarse-grained DEM cross-section profiles (docs/formats.md "Profiles (HDF5)").
//   /scene        attributes: every scene value, and the TOML text
//   /grid/y, /grid/z            bin centres
//   /mean/<field>, /std/<field> [ny][nz], mean and standard deviation over the sets
//   /fine/y, /fine/number_density   fine bins in y, [n_fine][nz]
//   /measurement  attributes: steady-state time, q6 cut-off, sets, ... (numbers and strings)
//   /history/<series>           the run's time series from the tilt on (time, kinetic_energy,
//                               flow_velocity); optional
//   /sets/flow_rate             the volume flow rate Σ φ vx ΔyΔz of each averaging set; optional
//   /wall/mean/<name>, /wall/std/<name>   [ny][2] the sidewall tractions from the wall contacts per
//                               y bin, columns z = −Lz/2, +Lz/2 (shear_stress, normal_stress;
//                               dem/coarse_grain.hpp); optional
//   /provenance   version, command line, wall time, threads, particle_steps_per_second
#include <map>
#include <optional>
#include <string>

#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/provenance.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::io {

constexpr int kProfilesFormatVersion = 1;

// Whether the run's steady-state test passed before its sets were measured (otherwise the
// averages are of a transient). In the file: the /measurement attribute steady_state.
enum class SteadyState { reached, not_reached };
// The file's text of an outcome: "reached" or "not reached".
std::string steady_state_text(SteadyState outcome);

struct Profiles {
  Scene scene;
  Eigen::VectorXd y, z;
  std::map<std::string, SectionMap> mean, std;
  Eigen::VectorXd fine_y;
  SectionMap fine_number_density;
  std::map<std::string, double> measurement;
  std::map<std::string, std::string> measurement_notes;
  std::optional<SteadyState> steady_state;  // absent in profiles not made by a DEM run (dumps)
  std::map<std::string, Eigen::VectorXd> history;
  Eigen::VectorXd set_flow_rate;
  std::map<std::string, SectionMap> wall_mean, wall_std;  // [ny][2]; empty: not measured
  Provenance provenance;

  std::size_t ny() const { return static_cast<std::size_t>(y.size()); }
  std::size_t nz() const { return static_cast<std::size_t>(z.size()); }
  // The mean of a field; throws naming the file and the field if it is absent.
  const SectionMap& field(const std::string& name) const;
  // A /measurement value, or `otherwise` where the file does not record it.
  double measured(const std::string& key, double otherwise) const {
    const auto it = measurement.find(key);
    return it == measurement.end() ? otherwise : it->second;
  }
};

void write_profiles(const std::string& path, const Profiles& profiles);  // atomic
Profiles read_profiles(const std::string& path);

}  // namespace granflow::io
