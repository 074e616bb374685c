#pragma once
// The field file: a continuum prediction on the cross-section (docs/formats.md "Field (HDF5)").
//   /grid/y, /grid/z              cell centres
//   /field/<name>                 [ny][nz]: vx, phi, pressure, inertial_number, mu, q6, ...
//   /wall/<name>                  along y at the sidewall: slip velocity, wall shear stress, ...
//   root attributes               height, flow_rate, solver statistics (numbers and strings)
//   /scene, /provenance           as in every granflow file
// Non-finite values are refused on writing: NaN or Inf never reaches a field file.
#include <map>
#include <string>

#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/provenance.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::io {

constexpr int kFieldFormatVersion = 1;

struct Field {
  Scene scene;
  Eigen::VectorXd y, z;
  std::map<std::string, SectionMap> maps;
  std::map<std::string, Eigen::VectorXd> wall;
  std::map<std::string, double> attributes;
  std::map<std::string, std::string> notes;
  Provenance provenance;

  const SectionMap& map(const std::string& name) const;
};

// The maps every field file has.
const std::vector<std::string>& required_field_maps();

void write_field(const std::string& path, const Field& field);  // atomic
Field read_field(const std::string& path);

}  // namespace granflow::io
