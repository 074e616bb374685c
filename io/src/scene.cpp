// Scene files: one list of keys (for_each_key) drives parsing, validation, HDF5 attributes and
// TOML output, so a key added once is read, checked and recorded everywhere.
#include "granflow/io/scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <span>
#include <sstream>

#include "granflow/io/error.hpp"
#include "granflow/io/profile_fields.hpp"
#include "granflow/io/text_file.hpp"

namespace granflow::io {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The file spellings of each closed choice (scene.hpp), in the order the messages list them.
template <class Choice>
struct Spelling {
  Choice value;
  const char* name;
};
constexpr Spelling<ShearRateScheme> kShearRateSchemes[] = {{ShearRateScheme::central, "central"},
                                                           {ShearRateScheme::forward, "forward"}};
constexpr Spelling<SolverMethod> kSolverMethods[] = {
    {SolverMethod::automatic, "auto"}, {SolverMethod::kinsol, "kinsol"}, {SolverMethod::cvode, "cvode"}};
constexpr Spelling<WallCondition> kWallConditions[] = {{WallCondition::coulomb, "coulomb"},
                                                       {WallCondition::no_slip, "no_slip"},
                                                       {WallCondition::frictionless, "frictionless"}};
constexpr Spelling<BreakdownPolicy> kBreakdownPolicies[] = {{BreakdownPolicy::fail, "fail"},
                                                            {BreakdownPolicy::extend, "extend"}};
constexpr Spelling<RheologyModel> kRheologyModels[] = {{RheologyModel::local, "local"},
                                                       {RheologyModel::nonlocal, "nonlocal"}};
constexpr Spelling<NonlocalForm> kNonlocalForms[] = {{NonlocalForm::steady, "steady"},
                                                     {NonlocalForm::dynamic, "dynamic"}};
constexpr Spelling<FluidityBase> kFluidityBases[] = {{FluidityBase::zero_flux, "zero_flux"},
                                                     {FluidityBase::no_fluidity, "no_fluidity"}};
constexpr Spelling<NonlocalSolver> kNonlocalSolvers[] = {{NonlocalSolver::fixed_point, "fixed_point"},
                                                         {NonlocalSolver::newton, "newton"}};
constexpr Spelling<OrderStart> kOrderStarts[] = {
    {OrderStart::flow, "flow"}, {OrderStart::ordered, "ordered"}, {OrderStart::disordered, "disordered"}};
constexpr Spelling<WallLaw> kWallLaws[] = {{WallLaw::constant_ratio, "constant_ratio"},
                                           {WallLaw::lateral_stress, "lateral_stress"}};

template <class Choice>
std::span<const Spelling<Choice>> spellings();
template <>
std::span<const Spelling<ShearRateScheme>> spellings() { return kShearRateSchemes; }
template <>
std::span<const Spelling<SolverMethod>> spellings() { return kSolverMethods; }
template <>
std::span<const Spelling<WallCondition>> spellings() { return kWallConditions; }
template <>
std::span<const Spelling<BreakdownPolicy>> spellings() { return kBreakdownPolicies; }
template <>
std::span<const Spelling<RheologyModel>> spellings() { return kRheologyModels; }
template <>
std::span<const Spelling<NonlocalForm>> spellings() { return kNonlocalForms; }
template <>
std::span<const Spelling<FluidityBase>> spellings() { return kFluidityBases; }
template <>
std::span<const Spelling<NonlocalSolver>> spellings() { return kNonlocalSolvers; }
template <>
std::span<const Spelling<OrderStart>> spellings() { return kOrderStarts; }
template <>
std::span<const Spelling<WallLaw>> spellings() { return kWallLaws; }

template <class Choice>
const char* spelling_of(Choice value) {
  for (const auto& [v, name] : spellings<Choice>())
    if (v == value) return name;
  return "?";
}

template <class Choice>
std::string spelling_list() {
  std::string out;
  for (const auto& [v, name] : spellings<Choice>()) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

// A value for a message: %g with the fewest digits (6 at least) that read back as the same
// double, so 0.1000001 is not shown as 0.1.
std::string shortest_number(double v) {
  char text[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (!std::isfinite(v) || std::strtod(text, nullptr) == v) break;
  }
  return text;
}

// An interval of allowed values, open or closed at each end.
struct Range {
  double lo, hi;
  bool lo_open, hi_open;
  bool contains(double v) const {
    if (std::isnan(v)) return false;
    bool above = lo_open ? v > lo : v >= lo;
    bool below = hi_open ? v < hi : v <= hi;
    return above && below;
  }
  std::string text() const {
    return std::string(lo_open ? "(" : "[") + shortest_number(lo) + ", " + shortest_number(hi) + (hi_open ? ")" : "]");
  }
};
constexpr Range kPositive{0.0, kInf, true, true};
constexpr Range kNonNegative{0.0, kInf, false, true};
constexpr Range kUnit{0.0, 1.0, false, true};  // [0, 1)

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  std::string t = s.str();
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // keep it a TOML float
  return t;
}

// Calls the visitor once per key with the table, the key, a reference to the value and its
// allowed values. The order is the file order of scene_to_toml.
template <class Visitor>
void for_each_key(Scene& s, Visitor&& v) {
  auto& c = s.channel;
  v.number("channel", "length", c.length, kPositive);
  v.number("channel", "width", c.width, kPositive);
  v.number("channel", "inclination_deg", c.inclination_deg, Range{0.0, 90.0, false, true});
  v.number("channel", "wall_friction", c.wall_friction, kNonNegative);
  v.number("channel", "base_thickness", c.base_thickness, kPositive);
  auto& p = s.particles;
  v.integer("particles", "count", p.count, Range{1.0, 1e8, false, false});
  v.number("particles", "diameter", p.diameter, kPositive);
  v.number("particles", "polydispersity", p.polydispersity, kUnit);
  v.number("particles", "friction", p.friction, kNonNegative);
  v.number("particles", "restitution", p.restitution, Range{0.0, 1.0, true, false});
  v.number("particles", "kn", p.kn, kPositive);
  v.number("particles", "kt_over_kn", p.kt_over_kn, kNonNegative);
  v.number("particles", "gamma_t_over_gamma_n", p.gamma_t_over_gamma_n, kNonNegative);
  auto& r = s.run;
  v.number("run", "dt", r.dt, Range{0.0, 0.1, true, false});
  v.number("run", "settle_time", r.settle_time, kNonNegative);
  v.integer("run", "sets", r.sets, Range{1.0, 1e6, false, false});
  v.number("run", "set_time", r.set_time, kPositive);
  v.integer("run", "seed", r.seed, Range{0.0, 9.2e18, false, false});
  v.number("run", "sample_interval", r.sample_interval, kPositive);
  v.number("run", "max_steady_wait", r.max_steady_wait, kNonNegative);
  v.number("run", "steady_window", r.steady_window, kPositive);
  auto& m = s.measure;
  v.number("measure", "bin_dy", m.bin_dy, kPositive);
  v.number("measure", "bin_dz", m.bin_dz, kPositive);
  v.number("measure", "fine_dy", m.fine_dy, kPositive);
  v.string_list("measure", "fields", m.fields, profile_field_names());
  v.number("measure", "q6_cutoff", m.q6_cutoff, kNonNegative);
  v.number("measure", "q6_layer_height", m.q6_layer_height, kPositive);
  v.choice("measure", "shear_rate_scheme", m.shear_rate_scheme);
  auto& n = s.continuum;
  v.integer("continuum", "ny", n.ny, Range{2.0, 1e5, false, false});
  v.integer("continuum", "nz", n.nz, Range{1.0, 1e5, false, false});
  v.choice("continuum", "method", n.method);
  v.number("continuum", "tolerance", n.tolerance, Range{0.0, 1.0, true, true});
  v.optional_number("continuum", "height", n.height, kPositive);
  v.choice("continuum", "wall_condition", n.wall_condition);
  v.number("continuum", "stretching", n.stretching, kUnit);
  v.number("continuum", "regularisation", n.regularisation, kNonNegative);
  v.number("continuum", "phi_floor", n.phi_floor, kUnit);
  v.choice("continuum", "breakdown", n.breakdown);
  v.choice("continuum", "rheology", n.rheology);
  v.optional_number("continuum", "nonlocal_amplitude", n.nonlocal_amplitude, Range{0.0, 10.0, true, false});
  v.optional_number("continuum", "nonlocal_amplitude_ordered", n.nonlocal_amplitude_ordered, Range{0.0, 10.0, true, false});
  v.choice("continuum", "nonlocal_form", n.nonlocal_form);
  v.choice("continuum", "fluidity_base", n.fluidity_base);
  v.choice("continuum", "nonlocal_solver", n.nonlocal_solver);
  v.choice("continuum", "order_start", n.order_start);
  v.choice("continuum", "wall_law", n.wall_law);
}

// Reads each key from a parsed TOML table, checking type and range.
class TomlReader {
 public:
  TomlReader(const toml::table& root, std::string source) : root_(root), source_(std::move(source)) {}

  void number(const char* table, const char* key, double& out, Range range) {
    const toml::node* node = find(table, key);
    if (!node) return;
    double value;
    if (auto f = node->as_floating_point()) {
      value = f->get();
    } else if (auto i = node->as_integer()) {
      value = static_cast<double>(i->get());
    } else {
      fail(table, key, std::string("must be a number, got ") + type_name(*node));
    }
    check_range(table, key, value, range);
    out = value;
  }

  void optional_number(const char* table, const char* key, std::optional<double>& out, Range range) {
    if (!find(table, key)) return;
    double value = 0.0;
    number(table, key, value, range);
    out = value;
  }

  void integer(const char* table, const char* key, std::int64_t& out, Range range) {
    const toml::node* node = find(table, key);
    if (!node) return;
    auto i = node->as_integer();
    if (!i) fail(table, key, std::string("must be an integer, got ") + type_name(*node));
    check_range(table, key, static_cast<double>(i->get()), range);
    out = i->get();
  }

  template <class Choice>
  void choice(const char* table, const char* key, Choice& out) {
    const toml::node* node = find(table, key);
    if (!node) return;
    auto s = node->as_string();
    if (!s) fail(table, key, std::string("must be a string, got ") + type_name(*node));
    for (const auto& [value, name] : spellings<Choice>()) {
      if (s->get() == name) {
        out = value;
        return;
      }
    }
    fail(table, key, "= \"" + s->get() + "\" is not one of " + spelling_list<Choice>());
  }

  void string_list(const char* table, const char* key, std::vector<std::string>& out,
                   const std::vector<std::string>& allowed) {
    const toml::node* node = find(table, key);
    if (!node) return;
    auto array = node->as_array();
    if (!array) fail(table, key, std::string("must be an array of strings, got ") + type_name(*node));
    std::vector<std::string> values;
    for (const toml::node& item : *array) {
      auto s = item.as_string();
      if (!s) fail(table, key, "must be an array of strings");
      bool known = false;
      for (const auto& a : allowed) known = known || a == s->get();
      if (!known) fail(table, key, "has unknown field \"" + s->get() + "\" (known: " + join(allowed) + ")");
      values.push_back(s->get());
    }
    out = values;
  }

  // After every key was read: anything left in the file is a typo or a key of another version.
  void reject_unknown() const {
    for (const auto& [table_name, node] : root_) {
      std::string t(table_name.str());
      auto table = node.as_table();
      if (!table || !known_tables_.count(t)) {
        throw Error(source_ + ": unknown " + (table ? "table [" + t + "]" : "key '" + t + "'") +
                    " (known tables: [channel] [particles] [run] [measure] [continuum])");
      }
      for (const auto& [key, value] : *table) {
        std::string k = t + "." + std::string(key.str());
        if (!known_keys_.count(k)) throw Error(source_ + ": unknown key '" + k + "'");
      }
    }
  }

 private:
  const toml::node* find(const char* table, const char* key) {
    known_tables_.insert(table);
    known_keys_.insert(std::string(table) + "." + key);
    const toml::node* t = root_.get(table);
    if (!t) return nullptr;
    if (!t->is_table()) throw Error(source_ + ": '" + table + "' must be a table [" + table + "]");
    return t->as_table()->get(key);
  }

  void check_range(const char* table, const char* key, double value, Range range) const {
    if (!range.contains(value)) {
      fail(table, key, "= " + shortest_number(value) + " is outside its allowed range " + range.text());
    }
  }

  [[noreturn]] void fail(const char* table, const char* key, const std::string& what) const {
    throw Error(source_ + ": " + table + "." + key + " " + what);
  }

  static std::string type_name(const toml::node& node) {
    switch (node.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date or time";
    }
  }

  template <class List>
  static std::string join(const List& items) {
    std::string out;
    for (const auto& i : items) out += (out.empty() ? "" : ", ") + std::string(i);
    return out;
  }

  const toml::table& root_;
  std::string source_;
  std::set<std::string> known_tables_, known_keys_;
};

// Collects (key, value) pairs.
struct ValueCollector {
  std::vector<std::pair<std::string, SceneValue>> values;
  void number(const char* t, const char* k, double& v, Range) { add(t, k, v); }
  void optional_number(const char* t, const char* k, std::optional<double>& v, Range) {
    if (v) add(t, k, *v);
  }
  void integer(const char* t, const char* k, std::int64_t& v, Range) { add(t, k, v); }
  template <class Choice>
  void choice(const char* t, const char* k, Choice& v) {
    add(t, k, std::string(name_of(v)));
  }
  void string_list(const char* t, const char* k, std::vector<std::string>& v,
                   const std::vector<std::string>&) {
    add(t, k, v);
  }
  void add(const char* t, const char* k, SceneValue v) {
    values.emplace_back(std::string(t) + "." + k, std::move(v));
  }
};

// Limits that involve more than one key, or an upper bound no range above states. Each is a
// bound a real scene stays far inside; beyond it the DEM or the continuum fails obscurely.
void check_limits(const Scene& s, const std::string& source) {
  auto fail = [&](const std::string& what) { throw Error(source + ": " + what); };
  auto at_most = [&](const char* key, double value, double max, const char* why) {
    if (value > max)
      fail(std::string(key) + " = " + shortest_number(value) + " is above " + shortest_number(max) + " (" + why + ")");
  };
  // Lengths are in particle diameters. 10^8 particles (the count limit) cover 10^4 x 10^4 d^2
  // with one layer: a longer or wider channel cannot hold a flow.
  at_most("channel.length", s.channel.length, 1e4, "10^8 particles, the count limit, cover at most 10^4 x 10^4 d^2");
  at_most("channel.width", s.channel.width, 1e4, "10^8 particles, the count limit, cover at most 10^4 x 10^4 d^2");
  if (s.continuum.height)
    at_most("continuum.height", *s.continuum.height, 1e4, "10^8 particles, the count limit, fill at most 10^4 d^3");
  // The base is a slice of a packed bed; its roughness needs about one diameter.
  at_most("channel.base_thickness", s.channel.base_thickness, 10.0, "the base's roughness needs about one diameter");
  // The unit of length is the mean diameter d: the scene's diameter is 1 up to a rescaling. The
  // mass goes as d^3 and the contact time as d^(3/2); 0.01 to 100 keeps both far from underflow.
  const Range diameters{0.01, 100.0, false, false};
  if (!diameters.contains(s.particles.diameter))
    fail("particles.diameter = " + shortest_number(s.particles.diameter) + " is outside " + diameters.text() +
         " (lengths are in units of the mean diameter)");
  // Time step against the contact time of the stiffest, lightest contact. Two of the smallest
  // particles (d_min = d (1 - polydispersity), m = rho pi d_min^3 / 6 = d_min^3 at rho = 6/pi)
  // have m_eff = m/2. The normal spring with the damping of restitution e oscillates with
  // omega^2 = kn/m_eff - gamma_n^2/4, which with gamma_n of e (dem/contact_law.hpp) gives the
  // contact time t_c = pi/omega = sqrt(m_eff (pi^2 + ln^2 e) / k). The tangential spring drives
  // the contact point with the rolling inertia too (m/(1 + m r^2/I) = 2m/7 for a sphere), so its
  // stiffness counts as 7/2 kt: k = max(kn, 3.5 kt). Velocity Verlet is stable for omega dt < 2;
  // a particle pressed by six contacts at once feels up to 6 k, so omega sqrt(6) dt < 2, i.e.
  // dt < 2 t_c/(pi sqrt 6) = t_c/3.85: dt <= t_c/4. The default (dt = 1e-4, kn = 2e5, e = 0.88,
  // polydispersity 0.05: t_c = 4.6e-3) is at t_c/46, a margin of 11.
  // An amplitude per state is the scene's pair, never one of the scene's with the rheology file's.
  if (s.continuum.nonlocal_amplitude_ordered && !s.continuum.nonlocal_amplitude)
    fail("continuum.nonlocal_amplitude_ordered is set without continuum.nonlocal_amplitude (A of the disordered "
         "state): set both, or neither to take the rheology file's");
  const double d_min = s.particles.diameter * (1.0 - s.particles.polydispersity);
  const double m_eff = 0.5 * d_min * d_min * d_min;
  const double log_e = std::log(s.particles.restitution);
  const double k = std::max(s.particles.kn, 3.5 * s.particles.kn * s.particles.kt_over_kn);
  const double pi = 3.14159265358979323846;
  const double contact_time = std::sqrt(m_eff * (pi * pi + log_e * log_e) / k);
  if (!(s.run.dt <= contact_time / 4.0))
    fail("run.dt = " + shortest_number(s.run.dt) + " is above a quarter of the contact time t_c = " +
         shortest_number(contact_time) + " of particles.kn = " + shortest_number(s.particles.kn) +
         " (velocity Verlet is unstable beyond dt = t_c/4 for a particle in six contacts; use dt <= " +
         shortest_number(contact_time / 4.0) + ")");
}

}  // namespace

const char* name_of(ShearRateScheme value) { return spelling_of(value); }
const char* name_of(SolverMethod value) { return spelling_of(value); }
const char* name_of(WallCondition value) { return spelling_of(value); }
const char* name_of(BreakdownPolicy value) { return spelling_of(value); }
const char* name_of(RheologyModel value) { return spelling_of(value); }
const char* name_of(NonlocalForm value) { return spelling_of(value); }
const char* name_of(FluidityBase value) { return spelling_of(value); }
const char* name_of(NonlocalSolver value) { return spelling_of(value); }
const char* name_of(OrderStart value) { return spelling_of(value); }
const char* name_of(WallLaw value) { return spelling_of(value); }

template <class Choice>
Choice choice_named(const std::string& name) {
  for (const auto& [value, spelling] : spellings<Choice>())
    if (name == spelling) return value;
  throw Error("'" + name + "' is not one of " + spelling_list<Choice>());
}
template ShearRateScheme choice_named<ShearRateScheme>(const std::string&);
template SolverMethod choice_named<SolverMethod>(const std::string&);
template WallCondition choice_named<WallCondition>(const std::string&);
template BreakdownPolicy choice_named<BreakdownPolicy>(const std::string&);
template RheologyModel choice_named<RheologyModel>(const std::string&);
template NonlocalForm choice_named<NonlocalForm>(const std::string&);
template FluidityBase choice_named<FluidityBase>(const std::string&);
template NonlocalSolver choice_named<NonlocalSolver>(const std::string&);
template OrderStart choice_named<OrderStart>(const std::string&);
template WallLaw choice_named<WallLaw>(const std::string&);

double inclination_rad(const ChannelSpec& channel) {
  return channel.inclination_deg * 3.14159265358979323846 / 180.0;
}

namespace {

// One --set SECTION.KEY=VALUE into the parsed table.
void apply_override(toml::table& root, const std::string& assignment) {
  const std::size_t equals = assignment.find('='), dot = assignment.find('.');
  if (equals == std::string::npos || dot == std::string::npos || dot > equals || dot == 0 || dot + 1 == equals ||
      assignment.find('.', dot + 1) < equals)
    throw Error("--set " + assignment + ": expected SECTION.KEY=VALUE (e.g. continuum.ny=80)", ErrorKind::bad_input);
  const std::string section = assignment.substr(0, dot), key = assignment.substr(dot + 1, equals - dot - 1);
  const std::string text = assignment.substr(equals + 1);
  if (text.empty()) throw Error("--set " + assignment + ": the value is empty", ErrorKind::bad_input);
  toml::table value;
  try {
    value = toml::parse(std::string_view("v = " + text), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    value.insert_or_assign("v", text);  // a bare word: a string
  }
  if (!root.contains(section)) root.insert(section, toml::table{});
  toml::table* table = root[section].as_table();
  if (!table) throw Error("--set " + assignment + ": '" + section + "' is not a table of the scene", ErrorKind::bad_input);
  table->insert_or_assign(key, *value.get("v"));
}

}  // namespace

Scene parse_scene(const std::string& toml_text, const std::string& source, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw Error(source + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                ": TOML syntax error: " + std::string(e.description()));
  }
  std::string named = source;
  for (const std::string& assignment : overrides) {
    apply_override(root, assignment);
    named += (named == source ? " with --set " : ", ") + assignment;
  }
  Scene scene;
  TomlReader reader(root, named);
  for_each_key(scene, reader);
  reader.reject_unknown();
  check_limits(scene, named);
  scene.source = source;
  scene.toml = overrides.empty() ? toml_text : scene_to_toml(scene);
  return scene;
}

Scene read_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scene(read_text_file(path, "scene file"), path, overrides);
}

std::vector<std::pair<std::string, SceneValue>> scene_values(const Scene& scene) {
  Scene copy = scene;
  ValueCollector collector;
  for_each_key(copy, collector);
  return collector.values;
}

std::string scene_to_toml(const Scene& scene) {
  std::ostringstream out;
  std::string table;
  for (const auto& [dotted, value] : scene_values(scene)) {
    auto dot = dotted.find('.');
    std::string t = dotted.substr(0, dot), key = dotted.substr(dot + 1);
    if (t != table) {
      out << (table.empty() ? "" : "\n") << "[" << t << "]\n";
      table = t;
    }
    out << key << " = ";
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) out << format_number(v);
          else if constexpr (std::is_same_v<T, std::int64_t>) out << v;
          else if constexpr (std::is_same_v<T, std::string>) out << '"' << v << '"';
          else {
            out << "[";
            for (std::size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << '"' << v[i] << '"';
            out << "]";
          }
        },
        value);
    out << "\n";
  }
  return out.str();
}

}  // namespace granflow::io
