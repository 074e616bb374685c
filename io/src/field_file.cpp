#include "granflow/io/field_file.hpp"

#include "granflow/io/atomic_file.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/standard_groups.hpp"

namespace granflow::io {

const std::vector<std::string>& required_field_maps() {
  static const std::vector<std::string> names = {"vx", "phi", "pressure", "inertial_number", "mu", "q6"};
  return names;
}

const SectionMap& Field::map(const std::string& name) const {
  auto it = maps.find(name);
  if (it == maps.end()) throw Error(scene.source + ": field has no map '" + name + "'");
  return it->second;
}

void write_field(const std::string& path, const Field& f) {
  for (const std::string& name : required_field_maps()) {
    if (!f.maps.count(name)) throw Error(path + ": field map '" + name + "' missing", ErrorKind::internal);
  }
  for (const auto& [name, map] : f.maps) {
    if (map.rows() != f.y.size() || map.cols() != f.z.size())
      throw Error(path + ": field map '" + name + "' does not match the grid", ErrorKind::internal);
    if (!map.allFinite()) throw Error(path + ": field map '" + name + "' has NaN or Inf; not written", ErrorKind::internal);
  }
  for (const auto& [name, values] : f.wall) {
    if (!values.allFinite()) throw Error(path + ": wall profile '" + name + "' has NaN or Inf; not written", ErrorKind::internal);
  }
  write_atomically(path, [&](const std::string& temporary) {
    Hdf5Writer out(temporary, "field", kFieldFormatVersion);
    write_scene_group(out, f.scene);
    out.write("/grid/y", f.y);
    out.write("/grid/z", f.z);
    for (const auto& [name, map] : f.maps) out.write("/field/" + name, map);
    for (const auto& [name, values] : f.wall) out.write("/wall/" + name, values);
    for (const auto& [name, value] : f.attributes) out.attribute("/", name, value);
    for (const auto& [name, value] : f.notes) out.attribute("/", name, value);
    write_provenance_group(out, f.provenance);
    out.close();
  });
}

Field read_field(const std::string& path) {
  Hdf5Reader in(path, "field", kFieldFormatVersion);
  Field f;
  f.scene = read_scene_group(in);
  f.y = in.read_vector("/grid/y");
  f.z = in.read_vector("/grid/z");
  for (const std::string& name : in.members("/field")) f.maps[name] = in.read_map("/field/" + name);
  for (const std::string& name : required_field_maps()) {
    if (!f.maps.count(name)) throw Error(path + ": missing dataset /field/" + name);
  }
  for (const std::string& name : in.members("/wall")) f.wall[name] = in.read_vector("/wall/" + name);
  for (const std::string& name : in.attribute_names("/")) {
    if (name == "granflow_format" || name == "format_version") continue;
    if (in.is_string_attribute("/", name)) f.notes[name] = in.read_string("/", name);
    else f.attributes[name] = in.read_number("/", name);
  }
  f.provenance = read_provenance_group(in);
  return f;
}

}  // namespace granflow::io
