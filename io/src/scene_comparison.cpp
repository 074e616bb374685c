#include "granflow/io/scene_comparison.hpp"

#include <cstdio>
#include <map>

namespace granflow::io {
namespace {

// A value as the message shows it: numbers to 10 significant digits (enough to tell apart the
// values a scene file holds), strings quoted.
std::string value_text(const SceneValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        char text[32];
        if constexpr (std::is_same_v<T, double>) {
          std::snprintf(text, sizeof text, "%.10g", v);
          return text;
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          return std::to_string(v);
        } else if constexpr (std::is_same_v<T, std::string>) {
          return "\"" + v + "\"";
        } else {
          std::string list = "[";
          for (std::size_t i = 0; i < v.size(); ++i) list += (i ? ", \"" : "\"") + v[i] + "\"";
          return list + "]";
        }
      },
      value);
}

}  // namespace

bool changes_the_prediction(const std::string& key) {
  if (key.starts_with("continuum.")) return true;
  if (key.starts_with("channel.")) return key != "channel.base_thickness";
  return key == "particles.count" || key == "particles.diameter" || key == "particles.polydispersity";
}

std::vector<std::string> prediction_differences(const Scene& a, const Scene& b) {
  // Keyed by name: an optional key (continuum.height) is listed only when set.
  std::map<std::string, std::string> in_a, in_b;
  std::vector<std::string> order;
  for (const auto& [key, value] : scene_values(a)) in_a[key] = value_text(value), order.push_back(key);
  for (const auto& [key, value] : scene_values(b)) {
    in_b[key] = value_text(value);
    if (!in_a.count(key)) order.push_back(key);
  }
  std::vector<std::string> differences;
  for (const std::string& key : order) {
    if (!changes_the_prediction(key)) continue;
    const std::string va = in_a.count(key) ? in_a[key] : "unset", vb = in_b.count(key) ? in_b[key] : "unset";
    if (va != vb) differences.push_back(key + " = " + vb + " (not " + va + ")");
  }
  return differences;
}

bool changes_the_flow(const std::string& key) {
  return key.starts_with("channel.") || key.starts_with("particles.") || key == "run.dt";
}

bool same_flow(const Scene& a, const Scene& b) {
  auto flow_values = [](const Scene& scene) {
    std::vector<std::pair<std::string, SceneValue>> values = scene_values(scene);
    std::erase_if(values, [](const auto& entry) { return !changes_the_flow(entry.first); });
    return values;
  };
  return flow_values(a) == flow_values(b);
}

}  // namespace granflow::io
