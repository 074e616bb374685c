#pragma once
// A scene: the channel, its particles, the DEM run, the measurements and the continuum solve.
// Read from TOML (docs/formats.md "Scene (TOML)"); every key has a default from the reference paper's
// base case, every value a physical range. Units: d = 1, m(d = 1) = 1, g = 1.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace granflow::io {

// The closed choices of a scene file. Each has one table of its file spellings (scene.cpp), which
// both the parser and name_of read.
enum class ShearRateScheme { central, forward };           // "central", "forward" (the paper's)
enum class SolverMethod { automatic, kinsol, cvode };      // "auto", "kinsol", "cvode"
enum class WallCondition { coulomb, no_slip, frictionless };  // "coulomb", "no_slip", "frictionless"
enum class BreakdownPolicy { fail, extend };               // "fail", "extend"
enum class RheologyModel { local, nonlocal };              // "local", "nonlocal"
enum class NonlocalForm { steady, dynamic };               // "steady", "dynamic"
enum class FluidityBase { zero_flux, no_fluidity };        // "zero_flux", "no_fluidity"
enum class NonlocalSolver { fixed_point, newton };         // "fixed_point", "newton"
enum class OrderStart { flow, ordered, disordered };       // "flow", "ordered", "disordered"
enum class WallLaw { constant_ratio, lateral_stress };     // "constant_ratio", "lateral_stress"

const char* name_of(ShearRateScheme value);
const char* name_of(SolverMethod value);
const char* name_of(WallCondition value);
const char* name_of(BreakdownPolicy value);
const char* name_of(RheologyModel value);
const char* name_of(NonlocalForm value);
const char* name_of(FluidityBase value);
const char* name_of(NonlocalSolver value);
const char* name_of(OrderStart value);
const char* name_of(WallLaw value);
// The choice spelled `name` in a scene file; throws granflow::Error listing the spellings.
template <class Choice>
Choice choice_named(const std::string& name);

struct ChannelSpec {
  double length = 20.0;           // Lx, periodic
  double width = 10.0;            // Lz, sidewalls at z = ±Lz/2
  double inclination_deg = 28.0;  // β
  double wall_friction = 0.1;     // μpw
  double base_thickness = 1.2;    // thickness of the bumpy-base slice
};

struct ParticleSpec {
  std::int64_t count = 9000;
  double diameter = 1.0;
  double polydispersity = 0.05;   // diameters uniform in d(1 ± polydispersity)
  double friction = 0.5;          // μp
  double restitution = 0.88;      // e; γn follows from e, kn and each pair's effective mass
  double kn = 2e5;
  double kt_over_kn = 2.0 / 7.0;
  double gamma_t_over_gamma_n = 0.5;  // Silbert et al. 2001 use γt = γn/2; 0 is also in use
};

struct RunSpec {
  double dt = 1e-4;
  double settle_time = 500.0;      // time after tilting before steady state is tested
  std::int64_t sets = 4;           // independent averaging windows (paper: 4)
  double set_time = 1000.0;        // length of each window (paper: 1000)
  std::int64_t seed = 1;
  double sample_interval = 0.5;    // time between measurement samples inside the windows
  double max_steady_wait = 2000.0; // give up waiting for a steady state after this long
  double steady_window = 100.0;    // the steady-state test's window (dem/steady_state.hpp)
};

struct MeasureSpec {
  double bin_dy = 1.0;
  double bin_dz = 1.0;
  double fine_dy = 0.05;                 // number-density bins
  std::vector<std::string> fields;       // empty = every field of the profile format
  double q6_cutoff = 0.0;                // in-layer neighbour distance; 0 = first minimum of g(r)
  double q6_layer_height = 0.1;          // in-layer neighbours have |Δy| below this
  ShearRateScheme shear_rate_scheme = ShearRateScheme::central;
};

struct ContinuumSpec {
  std::int64_t ny = 64;
  std::int64_t nz = 32;
  SolverMethod method = SolverMethod::automatic;
  double tolerance = 1e-6;
  std::optional<double> height;          // fixes H; otherwise H follows from the particle count
  WallCondition wall_condition = WallCondition::coulomb;
  double stretching = 0.0;               // grid stretching towards base and walls, in [0, 1)
  double regularisation = 0.0;           // final yield regularisation ε; 0 = driven down until Q settles
  double phi_floor = 0.3;                // the dense local law ends where φ(I) would fall below this
  BreakdownPolicy breakdown = BreakdownPolicy::fail;  // report a breakdown, or accept the well-posed extension
  RheologyModel rheology = RheologyModel::local;      // the local μ(I), or the nonlocal fluidity
  // A of ξ = A d/√|μ − μs|; absent: the rheology file's fitted A, else the glass-bead calibration
  // (fitting/nonlocal_amplitude.hpp)
  std::optional<double> nonlocal_amplitude;
  // A of the ordered state, interpolated in q6 with the rheology's weight; only with
  // nonlocal_amplitude (a scene's amplitudes are its own pair; that one alone: A is uniform)
  std::optional<double> nonlocal_amplitude_ordered;
  // Which steady states of the fluidity (continuum/nonlocal_fluidity.hpp), and g at the base.
  NonlocalForm nonlocal_form = NonlocalForm::steady;
  FluidityBase fluidity_base = FluidityBase::zero_flux;
  NonlocalSolver nonlocal_solver = NonlocalSolver::fixed_point;  // the coupling of g with the flow
  // Where the order closure's stress_ratio form starts the coupled solve of order and flow: the
  // stress ratio tan β of a channel whose walls carry no shear, or the bulk ordered or disordered
  // throughout (continuum/prediction.hpp); a closure with two steady states keeps the one it reaches.
  OrderStart order_start = OrderStart::flow;
  // The sidewalls' Coulomb stress: c_w μpw P with the rheology file's one ratio c_w, or
  // μpw f K*(I, q6) P with the bulk's lateral stress ratio at each height
  // (fitting/lateral_stress_ratio.hpp, continuum/prediction.hpp).
  WallLaw wall_law = WallLaw::constant_ratio;
};

struct Scene {
  ChannelSpec channel;
  ParticleSpec particles;
  RunSpec run;
  MeasureSpec measure;
  ContinuumSpec continuum;
  std::string source;  // the file name (or "<string>") the scene came from, for messages
  std::string toml;    // the TOML text it was read from ("" for a default scene)
};

// Parse and validate; throws granflow::Error with one line naming the key, value and range.
// Overrides "SECTION.KEY=VALUE" (the command line's --set) replace or add the key before the
// scene is checked, so that they obey every rule of the file; VALUE is a TOML value, or a bare
// word taken as a string (continuum.rheology=nonlocal). With overrides, messages name the source
// as "FILE with --set ..." and Scene::toml is the whole resulting scene.
Scene read_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});
Scene parse_scene(const std::string& toml_text, const std::string& source = "<string>",
                  const std::vector<std::string>& overrides = {});

// Every scene value as (dotted key, value), in file order; used for HDF5 attributes.
using SceneValue = std::variant<double, std::int64_t, std::string, std::vector<std::string>>;
std::vector<std::pair<std::string, SceneValue>> scene_values(const Scene& scene);

// A TOML document that parses back to the same scene.
std::string scene_to_toml(const Scene& scene);

// Derived quantities shared by all modules.
constexpr double kParticleDensity = 6.0 / 3.14159265358979323846;  // ρp: m = 1 for d = 1
double inclination_rad(const ChannelSpec& channel);

}  // namespace granflow::io
