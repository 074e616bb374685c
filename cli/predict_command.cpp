// granflow predict SCENE.toml --rheology RHEOLOGY.json [--q6 VALUE|PROFILES.h5] [--set S.K=V]... -o FIELD.h5
// Without --q6 the order field is the rheology file's closure when it has one (the scene alone).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "granflow/continuum/order_steady_states.hpp"
#include "granflow/continuum/prediction.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/field_file.hpp"
#include "granflow/io/memory_limit.hpp"
#include "granflow/io/output_path.hpp"
#include "granflow/io/scene.hpp"
#include "granflow/pipeline/prediction_band.hpp"

namespace granflow::cli {
namespace {

struct PredictOptions {
  std::string scene_path;
  std::string rheology_path;
  std::string q6;
  std::string output_path;
  bool no_band = false;
  bool order_branches = false;
  std::vector<std::string> overrides;  // --set SECTION.KEY=VALUE
};

// --q6 as a number, if it is one (otherwise it names a profiles file).
std::optional<double> q6_number(const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size()) return std::nullopt;
  return value;
}

// --q6: a number (uniform order) or a profiles file (its q6 map); absent: the rheology file's
// order closure at the scene's particle–wall friction, or without one, disordered.
continuum::Q6Source q6_source(const std::string& text, const fitting::RheologyFile& rheology, double mu_pw) {
  if (text.empty())
    return rheology.order_closure ? continuum::q6_from_closure(*rheology.order_closure, mu_pw, rheology.source)
                                  : continuum::uniform_q6(rheology.rheology.disordered.q6);
  if (const auto value = q6_number(text)) {
    if (!(*value >= 0.0 && *value <= 1.0)) throw Error("predict: --q6 " + text + " is outside [0, 1]");
    return continuum::uniform_q6(*value);
  }
  return continuum::q6_from_profiles(text);
}

// The steady states from the ordered and the disordered start, written into the field beside the
// prediction (which keeps the one its own order_start reaches).
void record_steady_states(const continuum::OrderSteadyStates& states, continuum::Prediction& p) {
  p.field.attributes["flow_rate_from_ordered_start"] = states.from_ordered.flow_rate;
  p.field.attributes["flow_rate_from_disordered_start"] = states.from_disordered.flow_rate;
  p.field.notes["order_steady_states"] = states.two ? "two" : "one";
}

void print_steady_states(const continuum::OrderSteadyStates& states, const io::Scene& scene) {
  std::printf("steady states            %s: flow rate %.6g from the ordered start (%d flow solves), %.6g from the "
              "disordered start (%d)%s%s\n",
              states.two ? "two" : "one", states.from_ordered.flow_rate, states.from_ordered.order_passes,
              states.from_disordered.flow_rate, states.from_disordered.order_passes,
              states.two ? "; written: the one from order_start = " : "",
              states.two ? io::name_of(scene.continuum.order_start) : "");
}

void print_summary(const continuum::Prediction& p, const io::Scene& scene, const continuum::Q6Source& q6,
                   const std::optional<pipeline::PredictionBand>& band, const std::string& output) {
  const auto& s = p.stats;
  std::printf("outcome                  %s\n", continuum::outcome_name(p.outcome));
  std::printf("q6                       %s\n", q6.source.c_str());
  if (scene.continuum.rheology == io::RheologyModel::nonlocal) {
    char amplitude[80];
    if (std::isfinite(p.nonlocal_amplitude_ordered))
      std::snprintf(amplitude, sizeof amplitude, "A_d = %.3g, A_o = %.3g", p.nonlocal_amplitude,
                    p.nonlocal_amplitude_ordered);
    else
      std::snprintf(amplitude, sizeof amplitude, "A = %.3g", p.nonlocal_amplitude);
    std::printf("rheology                 nonlocal fluidity, %s (%d %s iterations)\n", amplitude, p.nonlocal_iterations,
                scene.continuum.nonlocal_solver == io::NonlocalSolver::newton ? "coupled Newton" : "fixed-point");
  }
  if (q6.kind == continuum::Q6Kind::closure) {
    const fitting::OrderClosure& c = q6.closure;
    std::printf("order closure            %s: q_d %.3g, q_w %.3g, screening length %.3g d at mu_pw = %.3g\n",
                fitting::order_closure_form_name(c.form), c.q_disordered, c.q_wall, c.length(q6.wall_friction),
                q6.wall_friction);
    if (c.form == fitting::OrderClosureForm::stress_ratio)
      std::printf("order and flow           q_o %.3g below the stress ratio %.3g (width %.3g); %d flow solves\n",
                  c.q_ordered, c.stress_ratio_threshold, c.stress_ratio_width, p.order_passes);
  }
  if (scene.continuum.wall_law == io::WallLaw::lateral_stress)
    std::printf("wall friction mu_w       f mu_pw K*(I) = %.4g K*(I): %.4g over the sliding rows (%s, lateral_stress)\n",
                scene.channel.wall_friction, continuum::sliding_wall_friction(p),
                io::name_of(scene.continuum.wall_condition));
  else
    std::printf("wall friction mu_w       %.4g (%s)\n", scene.channel.wall_friction, io::name_of(scene.continuum.wall_condition));
  std::printf("height H                 %.6g\n", p.height);
  std::printf("flow rate (int phi vx)   %.6g\n", p.flow_rate);
  std::printf("surface centre velocity  %.6g\n", p.surface_centre_velocity);
  std::printf("max wall slip            %.6g\n", p.max_wall_slip);
  std::printf("fixed-bed height (centre) %.6g\n", p.fixed_bed_height);
  std::printf("regularisation           %.3g (flow rate changed %.3g relative over the last step)\n", p.regularisation,
              p.regularisation_flow_rate_change);
  if (!p.regularisation_limited_by.empty())
    std::printf("regularisation limited   %s\n", p.regularisation_limited_by.c_str());
  std::printf("solver                   %s on %s; %ld Newton iterations, %ld Jacobians, %ld time steps, "
              "%d continuation steps, %d phi updates\n",
              s.method.empty() ? "none" : s.method.c_str(), continuum::name_of(p.reduction), s.newton_iterations,
              s.jacobian_evaluations, s.time_steps, s.continuation_steps, s.phi_iterations);
  std::printf("run time                 %.3g ms\n", 1e3 * p.run_time_seconds);
  if (band)
    std::printf("flow rate band (fit)     %.6g ± %.3g (%d fitted parameters, %d more solves)%s%s\n", p.flow_rate,
                band->flow_rate_std, band->parameters, band->solves, band->note.empty() ? "" : "; ", band->note.c_str());
  std::printf("wrote                    %s\n", output.c_str());
}

// On a terminal: the band's axes done, the rate and the time left, on one line.
std::function<void(int, int)> band_progress() {
  if (!isatty(STDERR_FILENO)) return {};
  const auto start = std::chrono::steady_clock::now();
  return [start](int done, int axes) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double per_axis = done > 0 ? elapsed / done : 0.0;
    std::fprintf(stderr, "\rprediction band: axis %d of %d, %.2f s per axis, ETA %.1f s   ", done, axes, per_axis,
                 per_axis * (axes - done));
    if (done == axes) std::fprintf(stderr, "\n");
  };
}

void run_predict(const PredictOptions& options, const Invocation& invocation) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> inputs = {options.scene_path, options.rheology_path};
  if (!options.q6.empty() && !q6_number(options.q6)) inputs.push_back(options.q6);
  io::check_output_file(options.output_path, inputs);
  const io::Scene particle_scene = io::read_scene_file(options.scene_path, options.overrides);
  io::check_memory(particle_scene, "the continuum solve", io::continuum_memory_bytes(particle_scene));
  fitting::RheologyFile rheology = fitting::read_rheology_file(options.rheology_path);
  const double mu_pw = particle_scene.channel.wall_friction;
  continuum::Q6Source q6 = q6_source(options.q6, rheology, mu_pw);
  if (options.order_branches && !continuum::orders_on_the_flow(q6))
    throw Error("predict: --order-branches needs the stress_ratio order closure of the rheology file and no --q6 (q6 is " +
                q6.source + ")");
  // The wall friction of the continuum's Coulomb law: the rheology file's effective one; the
  // scene's own stays beside it in the field, for the check that a field is of a scene.
  const io::Scene scene = fitting::continuum_scene(rheology, particle_scene);
  continuum::Prediction p = continuum::predict(scene, rheology.rheology, q6);
  p.field.attributes["scene_wall_friction"] = mu_pw;
  std::optional<continuum::OrderSteadyStates> states;
  if (options.order_branches) {
    states = continuum::order_steady_states(scene, rheology.rheology, q6);
    record_steady_states(*states, p);
  }
  if (p.outcome == continuum::Outcome::local_model_breakdown && scene.continuum.breakdown != io::BreakdownPolicy::extend)
    throw Error(p.breakdown.text + "; set [continuum] breakdown = \"extend\" for the well-posed extension; " +
                    options.output_path + " was not written",
                ErrorKind::no_solution);
  // The band: the fit's covariance carried through the solve (pipeline/prediction_band.hpp).
  std::optional<pipeline::PredictionBand> band;
  if (!options.no_band) {
    band = pipeline::prediction_band({particle_scene, &rheology, q6, q6.kind == continuum::Q6Kind::closure}, p,
                                     band_progress());
    p.field.attributes["flow_rate_std"] = band->flow_rate_std;
    p.field.maps["vx_std"] = band->vx_std;
    if (!band->note.empty()) p.field.notes["flow_rate_std_note"] = band->note;
  }
  p.field.provenance = io::make_provenance(invocation.argc, invocation.argv);
  p.field.provenance.wall_time_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  io::write_field(options.output_path, p.field);
  print_summary(p, scene, q6, band, options.output_path);
  if (states) print_steady_states(*states, scene);
}

}  // namespace

void add_predict_command(CLI::App& app, const Invocation& invocation) {
  auto options = std::make_shared<PredictOptions>();
  CLI::App* predict = app.add_subcommand("predict", "Solve the continuum cross-section flow of a scene");
  predict->add_option("scene", options->scene_path, "Scene file (TOML)")->required();
  predict->add_option("--rheology", options->rheology_path, "Rheology file (JSON)")->required();
  predict->add_option("--q6", options->q6, "Order: a number (uniform) or a profiles file (its q6 map); default the rheology file's order "
                  "closure, or disordered without one");
  predict->add_option("-o,--output", options->output_path, "Field file to write (HDF5)")->required();
  predict->add_option("--set", options->overrides,
                      "Override a scene key, SECTION.KEY=VALUE (repeatable), checked like the file")
      ->expected(1)
      ->take_all();
  predict->add_flag("--no-band", options->no_band,
                    "Skip the prediction band (the fit's covariance carried through two more solves per fitted "
                    "parameter)");
  predict->add_flag("--order-branches", options->order_branches,
                    "With the stress_ratio order closure: solve order and flow also from the ordered and the "
                    "disordered start, and say whether they reach one steady state or two");
  predict->callback([options, invocation] { run_predict(*options, invocation); });
}

}  // namespace granflow::cli
