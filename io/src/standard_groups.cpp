#include "granflow/io/standard_groups.hpp"

#include <chrono>
#include <ctime>

#include "granflow/io/error.hpp"

namespace granflow::io {

void write_scene_group(Hdf5Writer& out, const Scene& scene) {
  for (const auto& [key, value] : scene_values(scene)) {
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::vector<std::string>>) {
            std::string joined;
            for (const auto& s : v) joined += (joined.empty() ? "" : ",") + s;
            out.attribute("/scene", key, joined);
          } else {
            out.attribute("/scene", key, v);
          }
        },
        value);
  }
  // The scene's own file text (with its comments) while it still says what the scene holds; a
  // scene changed after it was read is written from its values.
  const std::string values = scene_to_toml(scene);
  const bool source_current = !scene.toml.empty() && scene_to_toml(parse_scene(scene.toml, scene.source)) == values;
  out.attribute("/scene", "toml", source_current ? scene.toml : values);
}

Scene read_scene_group(const Hdf5Reader& in) {
  Scene scene = parse_scene(in.read_string("/scene", "toml"), in.path() + ":/scene");
  scene.source = in.path();
  return scene;
}

void write_provenance_group(Hdf5Writer& out, const Provenance& p) {
  out.attribute("/provenance", "version", p.version);
  out.attribute("/provenance", "command_line", p.command_line);
  out.attribute("/provenance", "wall_time_seconds", p.wall_time_seconds);
  out.attribute("/provenance", "threads", static_cast<std::int64_t>(p.threads));
  out.attribute("/provenance", "particle_steps_per_second", p.particle_steps_per_second);
  out.attribute("/provenance", "created", p.created);
}

Provenance read_provenance_group(const Hdf5Reader& in) {
  Provenance p;
  p.version = in.read_string("/provenance", "version");
  p.command_line = in.read_string("/provenance", "command_line");
  p.wall_time_seconds = in.read_number("/provenance", "wall_time_seconds");
  p.threads = static_cast<int>(in.read_integer("/provenance", "threads"));
  p.particle_steps_per_second = in.read_number("/provenance", "particle_steps_per_second");
  p.created = in.read_string("/provenance", "created");
  return p;
}

}  // namespace granflow::io
