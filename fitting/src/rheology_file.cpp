#include "granflow/fitting/rheology_file.hpp"

#include <cmath>
#include <fstream>
#include <type_traits>
#include <nlohmann/json.hpp>

#include "granflow/io/atomic_file.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/text_file.hpp"

namespace granflow::fitting {
namespace {

using nlohmann::json;

// A number, or null where it is not finite (an unknown standard error, a covariance at a bound).
json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

struct ParameterSlot {
  const char* name;
  double RheologyParameters::*member;
};
constexpr ParameterSlot kParameters[] = {
    {"q6", &RheologyParameters::q6},           {"mu_s", &RheologyParameters::mu_s},
    {"mu_m", &RheologyParameters::mu_m},       {"I0", &RheologyParameters::I0},
    {"phi_max", &RheologyParameters::phi_max}, {"a", &RheologyParameters::a},
    {"b", &RheologyParameters::b}};

// Typed access that names the file and the key: a wrong type is an error of the file, never a
// library exception.
class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw Error(source_ + ": " + key + " " + what);
  }
  const json& object(const json& parent, const char* name, const std::string& key) const {
    if (!parent.contains(name)) fail(key, "is missing");
    if (!parent[name].is_object()) fail(key, "must be an object");
    return parent[name];
  }
  double number(const json& value, const std::string& key) const {
    if (!value.is_number()) fail(key, "must be a number");
    const double v = value.get<double>();
    if (!std::isfinite(v)) fail(key, "is not finite");
    return v;
  }
  double number_or_null(const json& value, const std::string& key) const {
    return value.is_null() ? std::nan("") : number(value, key);
  }
  long count(const json& value, const std::string& key) const {
    if (!value.is_number_integer() || value.get<long long>() < 0) fail(key, "must be a non-negative integer");
    return value.get<long>();
  }
  std::string string(const json& value, const std::string& key) const {
    if (!value.is_string()) fail(key, "must be a string");
    return value.get<std::string>();
  }
  std::vector<std::string> strings(const json& value, const std::string& key) const {
    if (!value.is_array()) fail(key, "must be an array of strings");
    std::vector<std::string> out;
    for (const json& v : value) out.push_back(string(v, key));
    return out;
  }

 private:
  const std::string& source_;
};

void read_state(const json& root, const char* state, const std::string& source, RheologyParameters& p,
                StateFitSummary& summary) {
  const Reader r(source);
  if (!root.contains(state) || !root[state].is_object())
    throw Error(source + ": missing object \"" + state + "\"");
  const json& s = root[state];
  const std::string prefix = std::string(state) + ".";
  for (const ParameterSlot& slot : kParameters) {
    if (!s.contains(slot.name)) throw Error(source + ": " + state + "." + slot.name + " is missing");
    p.*slot.member = r.number(s[slot.name], prefix + slot.name);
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
    const json& e = r.object(s, "stderr", prefix + "stderr");
    for (const auto& [name, value] : e.items()) summary.standard_error[name] = r.number(value, prefix + "stderr." + name);
  }
  if (s.contains("n_points")) summary.n_points = r.count(s["n_points"], prefix + "n_points");
  if (s.contains("rms")) summary.rms = r.number(s["rms"], prefix + "rms");
  if (s.contains("rms_mu")) summary.rms_mu = r.number(s["rms_mu"], prefix + "rms_mu");
  if (s.contains("rms_phi")) summary.rms_phi = r.number(s["rms_phi"], prefix + "rms_phi");
  if (s.contains("correlation")) {
    const std::string key = prefix + "correlation";
    const json& c = r.object(s, "correlation", key);
    if (!c.contains("parameters")) r.fail(key + ".parameters", "is missing");
    summary.correlation_parameters = r.strings(c["parameters"], key + ".parameters");
    if (!c.contains("matrix") || !c["matrix"].is_array()) r.fail(key + ".matrix", "must be an array of rows");
    for (const json& row : c["matrix"]) {
      if (!row.is_array()) r.fail(key + ".matrix", "must be an array of rows");
      std::vector<double> values;
      for (const json& v : row) values.push_back(r.number_or_null(v, key + ".matrix"));
      if (values.size() != summary.correlation_parameters.size())
        throw Error(source + ": " + state + ".correlation.matrix rows must have one entry per parameter");
      summary.correlation.push_back(values);
    }
  }
  if (s.contains("at_bound")) summary.at_bound = r.strings(s["at_bound"], prefix + "at_bound");
  if (s.contains("shared")) summary.shared = r.strings(s["shared"], prefix + "shared");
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
      for (double v : row) r.push_back(number_or_null(v));
      matrix.push_back(r);
    }
    s["correlation"] = {{"parameters", summary.correlation_parameters}, {"matrix", matrix}};
  }
  if (!summary.at_bound.empty()) s["at_bound"] = summary.at_bound;
  if (!summary.shared.empty()) s["shared"] = summary.shared;
  return s;
}

// "order_closure": its form and the form's parameters in their ranges (q6 values in [0, 1];
// ℓ0 > 0 and ℓ1 ≥ 0, so that ℓ > 0 at every μpw ≥ 0; μ* and w positive), and what the fit wrote.
// A file without a form is of the wall_nucleation form.
void read_order_closure(const json& root, const Reader& r, RheologyFile& file) {
  const json& c = r.object(root, "order_closure", "order_closure");
  const std::string form = c.contains("form") ? r.string(c["form"], "order_closure.form") : "wall_nucleation";
  OrderClosure closure;
  if (form == "stress_ratio") closure.form = OrderClosureForm::stress_ratio;
  else if (form != "wall_nucleation")
    r.fail("order_closure.form", "\"" + form + "\" is not supported (\"wall_nucleation\" or \"stress_ratio\")");
  const std::size_t n = closure.parameter_count();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string key = std::string("order_closure.") + kOrderClosureParameters[i];
    if (!c.contains(kOrderClosureParameters[i])) r.fail(key, "is missing");
    closure.*kOrderClosureMembers[i] = r.number(c[kOrderClosureParameters[i]], key);
  }
  auto fraction = [&](double v, const char* key) {
    if (!(v >= 0.0 && v <= 1.0)) r.fail(std::string("order_closure.") + key, "must be in [0, 1]");
  };
  fraction(closure.q_disordered, "q_disordered");
  fraction(closure.q_wall, "q_wall");
  if (!(closure.length_0 > 0.0)) r.fail("order_closure.length_0", "must be positive");
  if (!(closure.length_per_wall_friction >= 0.0)) r.fail("order_closure.length_per_wall_friction", "must be non-negative");
  if (closure.form == OrderClosureForm::stress_ratio) {
    fraction(closure.q_ordered, "q_ordered");
    if (!(closure.stress_ratio_threshold > 0.0)) r.fail("order_closure.stress_ratio_threshold", "must be positive");
    if (!(closure.stress_ratio_width > 0.0)) r.fail("order_closure.stress_ratio_width", "must be positive");
  }
  file.order_closure = closure;

  OrderClosureFitSummary& fit = file.order_closure_fit;
  fit.standard_error.fill(std::nan(""));
  for (auto& row : fit.covariance) row.fill(std::nan(""));
  if (c.contains("stderr")) {
    const json& se = r.object(c, "stderr", "order_closure.stderr");
    for (std::size_t i = 0; i < n; ++i)
      if (se.contains(kOrderClosureParameters[i]))
        fit.standard_error[i] = r.number_or_null(se[kOrderClosureParameters[i]],
                                                 std::string("order_closure.stderr.") + kOrderClosureParameters[i]);
  }
  if (c.contains("covariance")) {
    const json& m = c["covariance"];
    const std::string shape = "must be a " + std::to_string(n) + " × " + std::to_string(n) + " array";
    if (!m.is_array() || m.size() != n) r.fail("order_closure.covariance", shape);
    for (std::size_t i = 0; i < n; ++i) {
      if (!m[i].is_array() || m[i].size() != n) r.fail("order_closure.covariance", shape);
      for (std::size_t j = 0; j < n; ++j) fit.covariance[i][j] = r.number_or_null(m[i][j], "order_closure.covariance");
    }
  }
  if (c.contains("n_points")) fit.n_points = r.count(c["n_points"], "order_closure.n_points");
  if (c.contains("rms")) fit.rms = r.number(c["rms"], "order_closure.rms");
  if (c.contains("scenes")) fit.scenes = r.strings(c["scenes"], "order_closure.scenes");
}

json write_order_closure(const OrderClosure& closure, const OrderClosureFitSummary& fit) {
  const std::size_t n = closure.parameter_count();
  json c;
  c["form"] = order_closure_form_name(closure.form);
  json se = json::object(), covariance = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    c[kOrderClosureParameters[i]] = closure.*kOrderClosureMembers[i];
    se[kOrderClosureParameters[i]] = number_or_null(fit.standard_error[i]);
    json row = json::array();
    for (std::size_t j = 0; j < n; ++j) row.push_back(number_or_null(fit.covariance[i][j]));
    covariance.push_back(row);
  }
  c["stderr"] = se;
  c["covariance"] = covariance;
  c["n_points"] = fit.n_points;
  c["rms"] = fit.rms;
  c["scenes"] = fit.scenes;
  return c;
}

// "nonlocal": the amplitude in (0, 10] (the scene key's range), and what the fit wrote.
void read_nonlocal_amplitude(const json& root, const Reader& r, RheologyFile& file) {
  const json& c = r.object(root, "nonlocal", "nonlocal");
  if (!c.contains("amplitude")) r.fail("nonlocal.amplitude", "is missing");
  NonlocalAmplitude a;
  a.value = r.number(c["amplitude"], "nonlocal.amplitude");
  if (!(a.value > 0.0 && a.value <= 10.0)) r.fail("nonlocal.amplitude", "must be in (0, 10]");
  auto choice = [&](const char* key, auto& out) {
    if (!c.contains(key)) return;
    const std::string name = r.string(c[key], std::string("nonlocal.") + key);
    try {
      out = io::choice_named<std::decay_t<decltype(out)>>(name);
    } catch (const Error& e) {
      r.fail(std::string("nonlocal.") + key, e.what());
    }
  };
  choice("form", a.form);
  choice("base", a.base);
  if (c.contains("stderr")) a.standard_error = r.number_or_null(c["stderr"], "nonlocal.stderr");
  if (c.contains("ordered_amplitude")) {
    a.ordered = r.number(c["ordered_amplitude"], "nonlocal.ordered_amplitude");
    if (!(*a.ordered > 0.0 && *a.ordered <= 10.0)) r.fail("nonlocal.ordered_amplitude", "must be in (0, 10]");
    if (c.contains("ordered_stderr"))
      a.ordered_standard_error = r.number_or_null(c["ordered_stderr"], "nonlocal.ordered_stderr");
    if (c.contains("correlation")) a.correlation = r.number_or_null(c["correlation"], "nonlocal.correlation");
    if (std::abs(a.correlation) > 1.0) r.fail("nonlocal.correlation", "must be in [-1, 1]");
  }
  if (c.contains("n_points")) a.n_points = r.count(c["n_points"], "nonlocal.n_points");
  if (c.contains("effective_points")) a.effective_points = r.number(c["effective_points"], "nonlocal.effective_points");
  if (c.contains("rms_log_velocity")) a.rms_log_velocity = r.number(c["rms_log_velocity"], "nonlocal.rms_log_velocity");
  if (c.contains("scenes")) a.scenes = r.strings(c["scenes"], "nonlocal.scenes");
  file.nonlocal_amplitude = a;
}

json write_nonlocal_amplitude(const NonlocalAmplitude& a) {
  json c = {{"amplitude", a.value},
            {"form", io::name_of(a.form)},
            {"base", io::name_of(a.base)},
            {"stderr", number_or_null(a.standard_error)},
            {"n_points", a.n_points},
            {"effective_points", a.effective_points},
            {"rms_log_velocity", a.rms_log_velocity},
            {"scenes", a.scenes}};
  if (a.ordered) {
    c["ordered_amplitude"] = *a.ordered;
    c["ordered_stderr"] = number_or_null(a.ordered_standard_error);
    c["correlation"] = number_or_null(a.correlation);
  }
  return c;
}

// "wall_lateral_stress": the lateral stress ratio's four parameters and their covariance, the I
// range it was fitted on, and the wall's sliding fraction (fitting/lateral_stress_ratio.hpp,
// wall_friction.hpp).
void read_wall_lateral_stress(const json& root, const Reader& r, RheologyFile& file) {
  const std::string key = "wall_lateral_stress";
  const json& c = r.object(root, "wall_lateral_stress", key);
  LateralStressRatio law;
  if (c.contains("form")) {
    try {
      law.form = lateral_stress_form_named(r.string(c["form"], key + ".form"));
    } catch (const Error& e) {
      r.fail(key + ".form", e.what());
    }
  }
  for (std::size_t k = 0; k < 4; ++k) {
    const char* name = kLateralStressParameters[k];
    if (!c.contains(name)) r.fail(key + "." + name, "is missing");
    law.k[k] = r.number(c[name], key + "." + name);
  }
  if (!c.contains("I_range") || !c["I_range"].is_array() || c["I_range"].size() != 2)
    r.fail(key + ".I_range", "must be [I_min, I_max]");
  law.I_min = r.number(c["I_range"][0], key + ".I_range");
  law.I_max = r.number(c["I_range"][1], key + ".I_range");
  if (!(law.I_min >= 0.0 && law.I_max >= law.I_min)) r.fail(key + ".I_range", "must have 0 <= I_min <= I_max");
  law.covariance.setConstant(NAN);
  if (c.contains("covariance")) {
    const json& m = c["covariance"];
    if (!m.is_array() || m.size() != 4) r.fail(key + ".covariance", "must be a 4 x 4 array");
    for (std::size_t i = 0; i < 4; ++i) {
      if (!m[i].is_array() || m[i].size() != 4) r.fail(key + ".covariance", "must be a 4 x 4 array");
      for (std::size_t j = 0; j < 4; ++j)
        law.covariance(Eigen::Index(i), Eigen::Index(j)) = r.number_or_null(m[i][j], key + ".covariance");
    }
  }
  if (c.contains("n_points")) law.n_bins = std::size_t(r.count(c["n_points"], key + ".n_points"));
  if (c.contains("rms")) law.rms = r.number(c["rms"], key + ".rms");
  const json& f = r.object(c, "sliding_fraction", key + ".sliding_fraction");
  WallFrictionRatio fraction;
  if (!f.contains("value")) r.fail(key + ".sliding_fraction.value", "is missing");
  fraction.value = r.number(f["value"], key + ".sliding_fraction.value");
  if (!(fraction.value > 0.0)) r.fail(key + ".sliding_fraction.value", "must be positive");
  if (f.contains("stderr")) fraction.standard_error = r.number_or_null(f["stderr"], key + ".sliding_fraction.stderr");
  if (f.contains("n_points")) fraction.n_bins = std::size_t(r.count(f["n_points"], key + ".sliding_fraction.n_points"));
  if (f.contains("n_contact_points"))
    fraction.n_contact_bins = std::size_t(r.count(f["n_contact_points"], key + ".sliding_fraction.n_contact_points"));
  file.rheology.lateral_stress_ratio = law;
  file.wall_sliding_fraction = fraction;
}

json write_wall_lateral_stress(const LateralStressRatio& law, const WallFrictionRatio& fraction) {
  json c;
  c["form"] = name_of(law.form);
  json covariance = json::array();
  for (std::size_t i = 0; i < 4; ++i) {
    c[kLateralStressParameters[i]] = law.k[i];
    json row = json::array();
    for (std::size_t j = 0; j < 4; ++j) row.push_back(number_or_null(law.covariance(Eigen::Index(i), Eigen::Index(j))));
    covariance.push_back(row);
  }
  c["covariance"] = covariance;
  c["I_range"] = {law.I_min, law.I_max};
  c["n_points"] = law.n_bins;
  c["rms"] = law.rms;
  c["sliding_fraction"] = {{"value", fraction.value},
                           {"stderr", number_or_null(fraction.standard_error)},
                           {"n_points", fraction.n_bins},
                           {"n_contact_points", fraction.n_contact_bins}};
  return c;
}

}  // namespace

RheologyFile parse_rheology(const std::string& json_text, const std::string& source) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::exception& e) {  // a syntax error, or a number beyond the double range
    throw Error(source + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!root.is_object()) throw Error(source + ": a rheology file must be a JSON object");
  const Reader r(source);
  RheologyFile file;
  file.source = source;
  read_state(root, "disordered", source, file.rheology.disordered, file.disordered_fit);
  read_state(root, "ordered", source, file.rheology.ordered, file.ordered_fit);
  const std::string interpolation =
      root.contains("interpolation") ? r.string(root["interpolation"], "interpolation") : "linear_q6";
  if (interpolation != "linear_q6")
    throw Error(source + ": interpolation \"" + interpolation + "\" is not supported (only \"linear_q6\")");
  if (!(file.rheology.ordered.q6 > file.rheology.disordered.q6))
    throw Error(source + ": ordered.q6 must be larger than disordered.q6 for the linear_q6 interpolation");
  const std::string measure =
      root.contains("friction_measure") ? r.string(root["friction_measure"], "friction_measure") : "invariant";
  try {
    file.measure = parse_friction_measure(measure);
  } catch (const Error& e) {
    throw Error(source + ": friction_measure: " + e.what());
  }
  if (root.contains("wall_friction_ratio")) {
    const json& w = root["wall_friction_ratio"];
    if (!w.is_object() || !w.contains("value") || !w["value"].is_number() || !(w["value"].get<double>() > 0.0) ||
        !std::isfinite(w["value"].get<double>()))
      throw Error(source + ": wall_friction_ratio.value must be a positive number");
    WallFrictionRatio ratio;
    ratio.value = w["value"].get<double>();
    ratio.standard_error = w.contains("stderr") ? r.number_or_null(w["stderr"], "wall_friction_ratio.stderr") : NAN;
    ratio.n_bins = w.contains("n_points") ? std::size_t(r.count(w["n_points"], "wall_friction_ratio.n_points")) : 0;
    ratio.n_contact_bins =
        w.contains("n_contact_points") ? std::size_t(r.count(w["n_contact_points"], "wall_friction_ratio.n_contact_points")) : 0;
    file.wall_friction_ratio = ratio;
  }
  if (root.contains("order_closure")) read_order_closure(root, r, file);
  if (root.contains("nonlocal")) read_nonlocal_amplitude(root, r, file);
  if (root.contains("wall_lateral_stress")) read_wall_lateral_stress(root, r, file);
  return file;
}

double continuum_wall_friction(const RheologyFile& file, double mu_pw, io::WallLaw law) {
  if (law == io::WallLaw::lateral_stress) {
    if (!file.rheology.lateral_stress_ratio || !file.wall_sliding_fraction)
      throw Error(file.source + ": has no wall_lateral_stress section, which [continuum] wall_law = \"lateral_stress\" "
                  "needs (refit with granflow fit in the continuum measure, or use wall_law = \"constant_ratio\")",
                  ErrorKind::bad_input);
    return file.wall_sliding_fraction->value * mu_pw;
  }
  return file.wall_friction_ratio ? file.wall_friction_ratio->value * mu_pw : mu_pw;
}

io::Scene continuum_scene(const RheologyFile& file, const io::Scene& particle_scene) {
  io::Scene scene = particle_scene;
  scene.channel.wall_friction =
      continuum_wall_friction(file, particle_scene.channel.wall_friction, particle_scene.continuum.wall_law);
  const io::ContinuumSpec& cs = particle_scene.continuum;
  if (cs.nonlocal_amplitude || cs.nonlocal_amplitude_ordered || !file.nonlocal_amplitude) return scene;
  const NonlocalAmplitude& a = *file.nonlocal_amplitude;
  if (cs.rheology == io::RheologyModel::nonlocal && (cs.nonlocal_form != a.form || cs.fluidity_base != a.base))
    throw Error(file.source + ": nonlocal.amplitude was fitted with nonlocal_form = " + io::name_of(a.form) +
                    ", fluidity_base = " + io::name_of(a.base) + "; " + particle_scene.source + " asks for " +
                    io::name_of(cs.nonlocal_form) + ", " + io::name_of(cs.fluidity_base) +
                    ": set [continuum] nonlocal_amplitude, or refit with granflow fit --nonlocal-form " +
                    io::name_of(cs.nonlocal_form) + " --fluidity-base " + io::name_of(cs.fluidity_base),
                ErrorKind::bad_input);
  scene.continuum.nonlocal_amplitude = a.value;
  scene.continuum.nonlocal_amplitude_ordered = a.ordered;
  return scene;
}

RheologyFile read_rheology_file(const std::string& path) {
  return parse_rheology(io::read_text_file(path, "rheology file"), path);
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
    root["wall_friction_ratio"]["stderr"] = number_or_null(w.standard_error);
  }
  if (file.order_closure) root["order_closure"] = write_order_closure(*file.order_closure, file.order_closure_fit);
  if (file.nonlocal_amplitude) root["nonlocal"] = write_nonlocal_amplitude(*file.nonlocal_amplitude);
  if (file.rheology.lateral_stress_ratio && file.wall_sliding_fraction)
    root["wall_lateral_stress"] = write_wall_lateral_stress(*file.rheology.lateral_stress_ratio, *file.wall_sliding_fraction);
  return root.dump(2) + "\n";
}

void write_rheology_file(const std::string& path, const RheologyFile& file) {
  std::string text = rheology_to_json(file);
  // A file its own reader would refuse (a fit ended on nonsense, e.g. I0 = 0) is not written.
  try {
    parse_rheology(text, path);
  } catch (const Error& e) {
    throw Error(path + " was not written: the rheology breaks the file's rules (" + e.what() + ")");
  }
  io::write_atomically(path, [&](const std::string& temporary) {
    std::ofstream out(temporary);
    out << text;
    out.close();
    if (!out) throw Error(path + ": cannot write rheology file");
  });
}

}  // namespace granflow::fitting
