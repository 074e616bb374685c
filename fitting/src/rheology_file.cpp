#include "granflow/fitting/rheology_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "granflow/io/atomic_file.hpp"
#include "granflow/io/error.hpp"

namespace granflow::fitting {
namespace {

using nlohmann::json;

struct ParameterSlot {
  const char* name;
  double RheologyParameters::*member;
};
constexpr ParameterSlot kParameters[] = {
    {"q6", &RheologyParameters::q6},           {"mu_s", &RheologyParameters::mu_s},
    {"mu_m", &RheologyParameters::mu_m},       {"I0", &RheologyParameters::I0},
    {"phi_max", &RheologyParameters::phi_max}, {"a", &RheologyParameters::a},
    {"b", &RheologyParameters::b}};

void read_state(const json& root, const char* state, const std::string& source, RheologyParameters& p,
                StateFitSummary& summary) {
  if (!root.contains(state) || !root[state].is_object())
    throw Error(source + ": missing object \"" + state + "\"");
  const json& s = root[state];
  for (const ParameterSlot& slot : kParameters) {
    if (!s.contains(slot.name)) throw Error(source + ": " + state + "." + slot.name + " is missing");
    if (!s[slot.name].is_number()) throw Error(source + ": " + state + "." + slot.name + " must be a number");
    double v = s[slot.name].get<double>();
    if (!std::isfinite(v)) throw Error(source + ": " + state + "." + slot.name + " is not finite");
    p.*slot.member = v;
  }
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) throw Error(source + ": " + state + ": " + what);
  };
  need(p.q6 >= 0.0 && p.q6 <= 1.0, "q6 = " + std::to_string(p.q6) + " is outside [0, 1]");
  need(p.mu_s > 0.0 && p.mu_m > p.mu_s, "needs 0 < mu_s < mu_m");
  need(p.I0 > 0.0, "needs I0 > 0");
  need(p.phi_max > 0.0 && p.phi_max < 0.75, "needs 0 < phi_max < 0.75");
  need(p.a >= 0.0 && p.b > 0.0, "needs a >= 0 and b > 0");
  if (s.contains("stderr")) {
    for (const auto& [name, value] : s["stderr"].items()) {
      if (!value.is_number()) throw Error(source + ": " + state + ".stderr." + name + " must be a number");
      summary.standard_error[name] = value.get<double>();
    }
  }
  if (s.contains("n_points")) summary.n_points = s["n_points"].get<long>();
  if (s.contains("rms")) summary.rms = s["rms"].get<double>();
  if (s.contains("rms_mu")) summary.rms_mu = s["rms_mu"].get<double>();
  if (s.contains("rms_phi")) summary.rms_phi = s["rms_phi"].get<double>();
  if (s.contains("correlation")) {
    const json& c = s["correlation"];
    summary.correlation_parameters = c.at("parameters").get<std::vector<std::string>>();
    for (const json& row : c.at("matrix")) {
      std::vector<double> values;
      for (const json& v : row) values.push_back(v.is_null() ? std::nan("") : v.get<double>());
      if (values.size() != summary.correlation_parameters.size())
        throw Error(source + ": " + state + ".correlation.matrix rows must have one entry per parameter");
      summary.correlation.push_back(values);
    }
  }
  if (s.contains("at_bound")) summary.at_bound = s["at_bound"].get<std::vector<std::string>>();
  if (s.contains("shared")) summary.shared = s["shared"].get<std::vector<std::string>>();
}

json write_state(const RheologyParameters& p, const StateFitSummary& summary) {
  json s;
  for (const ParameterSlot& slot : kParameters) s[slot.name] = p.*slot.member;
  if (!summary.standard_error.empty()) s["stderr"] = summary.standard_error;
  if (summary.n_points) s["n_points"] = *summary.n_points;
  if (summary.rms) s["rms"] = *summary.rms;
  if (summary.rms_mu) s["rms_mu"] = *summary.rms_mu;
  if (summary.rms_phi) s["rms_phi"] = *summary.rms_phi;
  if (!summary.correlation_parameters.empty()) {
    json matrix = json::array();
    for (const std::vector<double>& row : summary.correlation) {
      json r = json::array();
      for (double v : row) r.push_back(std::isfinite(v) ? json(v) : json(nullptr));
      matrix.push_back(r);
    }
    s["correlation"] = {{"parameters", summary.correlation_parameters}, {"matrix", matrix}};
  }
  if (!summary.at_bound.empty()) s["at_bound"] = summary.at_bound;
  if (!summary.shared.empty()) s["shared"] = summary.shared;
  return s;
}

}  // namespace

RheologyFile parse_rheology(const std::string& json_text, const std::string& source) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw Error(source + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!root.is_object()) throw Error(source + ": a rheology file must be a JSON object");
  RheologyFile file;
  file.source = source;
  try {
    read_state(root, "disordered", source, file.rheology.disordered, file.disordered_fit);
    read_state(root, "ordered", source, file.rheology.ordered, file.ordered_fit);
  } catch (const json::exception& e) {
    throw Error(source + ": " + std::string(e.what()));
  }
  std::string interpolation = root.value("interpolation", std::string("linear_q6"));
  if (interpolation != "linear_q6")
    throw Error(source + ": interpolation \"" + interpolation + "\" is not supported (only \"linear_q6\")");
  if (!(file.rheology.ordered.q6 > file.rheology.disordered.q6))
    throw Error(source + ": ordered.q6 must be larger than disordered.q6 for the linear_q6 interpolation");
  const std::string measure = root.value("friction_measure", std::string("invariant"));
  try {
    file.measure = parse_friction_measure(measure);
  } catch (const Error& e) {
    throw Error(source + ": friction_measure: " + e.what());
  }
  if (root.contains("wall_friction_ratio")) {
    const json& w = root["wall_friction_ratio"];
    if (!w.is_object() || !w.contains("value") || !w["value"].is_number() || !(w["value"].get<double>() > 0.0))
      throw Error(source + ": wall_friction_ratio.value must be a positive number");
    WallFrictionRatio r;
    r.value = w["value"].get<double>();
    r.standard_error = w.contains("stderr") && w["stderr"].is_number() ? w["stderr"].get<double>() : NAN;
    r.n_bins = w.contains("n_points") ? w["n_points"].get<std::size_t>() : 0;
    r.n_contact_bins = w.contains("n_contact_points") ? w["n_contact_points"].get<std::size_t>() : 0;
    file.wall_friction_ratio = r;
  }
  return file;
}

double continuum_wall_friction(const RheologyFile& file, double mu_pw) {
  return file.wall_friction_ratio ? file.wall_friction_ratio->value * mu_pw : mu_pw;
}

RheologyFile read_rheology_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open rheology file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_rheology(text.str(), path);
}

std::string rheology_to_json(const RheologyFile& file) {
  json root;
  root["disordered"] = write_state(file.rheology.disordered, file.disordered_fit);
  root["ordered"] = write_state(file.rheology.ordered, file.ordered_fit);
  root["interpolation"] = "linear_q6";
  root["friction_measure"] = friction_measure_name(file.measure);
  if (file.wall_friction_ratio) {
    const WallFrictionRatio& w = *file.wall_friction_ratio;
    root["wall_friction_ratio"] = {{"value", w.value}, {"n_points", w.n_bins}, {"n_contact_points", w.n_contact_bins}};
    root["wall_friction_ratio"]["stderr"] = std::isfinite(w.standard_error) ? json(w.standard_error) : json(nullptr);
  }
  return root.dump(2) + "\n";
}

void write_rheology_file(const std::string& path, const RheologyFile& file) {
  std::string text = rheology_to_json(file);
  io::write_atomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary);
    out << text;
    out.close();
    if (!out) throw Error(path + ": cannot write rheology file");
  });
}

}  // namespace granflow::fitting
