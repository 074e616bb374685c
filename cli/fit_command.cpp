// granflow fit PROFILES.h5|DATA.csv... -o RHEOLOGY.json: select the ordered and disordered bins,
// fit μ(I) and φ(I) to each with Ceres (the rules: pipeline/rheology_from_data.hpp), print the
// paper's Table I layout with standard errors, write the rheology file; --check compares the fitted q6-weighted model with every flowing bin.
#include <unistd.h>

#include <array>
#include <chrono>
#include <functional>
#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "granflow/fitting/bin_selection.hpp"
#include "granflow/fitting/fit_data.hpp"
#include "granflow/fitting/model_check.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/fitting/rheology_fit.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/output_path.hpp"
#include "granflow/pipeline/rheology_from_data.hpp"

namespace granflow::cli {
namespace {

using namespace granflow::fitting;

struct FitCommandOptions {
  std::vector<std::string> inputs;
  std::string output_path;
  SelectionRules rules;
  std::string share;
  std::string robust = "none";
  double robust_scale = 0.0;
  double mu_std_floor = 1e-3, phi_std_floor = 1e-3;
  int variance_pool = static_cast<int>(FitOptions{}.variance_pool);
  std::string covariance = "scaled";
  std::string measure = "invariant";
  std::string fallback;  // rheology file for a state with too few bins
  bool check = false;
  double check_tolerance = 0.1;
  int worst = 5;
  bool no_nonlocal = false;  // skip the nonlocal amplitude
  std::vector<std::string> nonlocal_profiles;  // more beds A is fitted to
  std::string order_closure = "stress_ratio";
  std::string lateral_stress_form = "linear_I";
  std::string nonlocal_form = "steady", fluidity_base = "zero_flux", amplitude_form = "uniform";
};

void print_selection(const BinSelection& s, const SelectionRules& rules, std::size_t n_inputs) {
  std::printf("bins: %zu from %zu input%s (a dropped bin is counted by the first rule that drops it)\n", s.total,
              n_inputs, n_inputs == 1 ? "" : "s");
  for (const RuleCount& r : s.dropped) std::printf("  dropped %8zu  %s\n", r.count, r.rule.c_str());
  std::printf("  fitted  %8zu  disordered: q6 < %g\n", s.disordered.size(), rules.disordered_q6_max);
  std::printf("  fitted  %8zu  ordered: q6 > %g\n", s.ordered.size(), rules.ordered_q6_min);
}

// "0.3800 ± 0.0012", "0.3800 (on bound)" or "0.3800 ± n/a".
std::string cell(const StateFit& fit, std::size_t i) {
  char text[64];
  const Parameter p = kParameters[i];
  const double v = value_of(fit.parameters, p), e = fit.standard_error[i];
  bool on_bound = false;
  for (Parameter b : fit.at_bound) on_bound = on_bound || b == p;
  if (on_bound) std::snprintf(text, sizeof text, "%.4f (on bound)", v);
  else if (std::isfinite(e)) std::snprintf(text, sizeof text, "%.4f ± %.4f", v, e);
  else std::snprintf(text, sizeof text, "%.4f ± n/a", v);
  return text;
}

void print_table(const std::vector<StateFit>& fits) {
  std::printf("\nrheology (the paper's Table I layout; q6 is the mean q6 of the fitted bins; ± one standard error)\n");
  std::printf("%-11s %-6s", "state", "q6");
  for (Parameter p : kParameters) std::printf(" %-17s", parameter_name(p));
  std::printf(" %7s %7s\n", "n", "rms");
  for (const StateFit& f : fits) {
    std::printf("%-11s %-6.3f", f.name.c_str(), f.parameters.q6);
    for (std::size_t i = 0; i < kParameters.size(); ++i) {
      // "±" is two bytes in UTF-8: pad by bytes + 1 to keep the columns.
      const std::string c = cell(f, i);
      std::printf(" %-*s", c.find("±") == std::string::npos ? 17 : 18, c.c_str());
    }
    std::printf(" %7zu %7.3f\n", f.n_points, f.rms);
  }
  for (const StateFit& f : fits) {
    std::printf("\n%s: reduced chi-square mu %.3g, phi %.3g; rms residual mu %.3g, phi %.3g; %d iterations\n",
                f.name.c_str(), f.reduced_chi_square_mu, f.reduced_chi_square_phi, f.rms_mu, f.rms_phi,
                f.iterations);
    if (!f.shared.empty()) {
      std::printf("  shared with the other state:");
      for (Parameter p : f.shared) std::printf(" %s", parameter_name(p));
      std::printf("\n");
    }
    for (Parameter p : f.at_bound)
      std::printf("  warning: %s is on its bound; it was held fixed for the covariance\n", parameter_name(p));
    if (!f.covariance_available) {
      std::printf("  no standard errors: %s\n", f.covariance_note.c_str());
      continue;
    }
    std::printf("  correlation %8s", "");
    for (Parameter p : kParameters) std::printf(" %7s", parameter_name(p));
    std::printf("\n");
    for (std::size_t i = 0; i < kParameters.size(); ++i) {
      std::printf("  %19s", parameter_name(kParameters[i]));
      for (std::size_t j = 0; j < kParameters.size(); ++j) {
        const double c = f.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        if (std::isfinite(c)) std::printf(" %7.3f", c);
        else std::printf(" %7s", "-");
      }
      std::printf("\n");
    }
  }
}

void print_check(const ModelCheck& c) {
  std::printf("\nmodel check (q6-weighted rheology) on %zu flowing bins: within ±%g%%: mu %.1f%%, phi %.1f%%, both %.1f%%\n",
              c.n_bins, 100 * c.tolerance, 100 * c.mu_within, 100 * c.phi_within, 100 * c.both_within);
  if (c.worst.empty()) return;
  std::printf("  worst bins: %8s %6s %8s %8s %8s %8s %8s %8s  origin\n", "I", "q6", "mu", "mu_th", "err", "phi",
              "phi_th", "err");
  for (const BinPrediction& p : c.worst)
    std::printf("  %11s %8.4f %6.3f %8.4f %8.4f %7.1f%% %8.4f %8.4f %7.1f%%  %s\n", "", p.I, p.q6, p.mu, p.mu_th,
                100 * p.mu_error, p.phi, p.phi_th, 100 * p.phi_error, p.origin.c_str());
}

// The order closure (fitting/order_closure.hpp): its parameters with the scene-clustered standard
// errors, and the q6 RMS it leaves on each map it was fitted to (in-sample).
void print_order_closure(const pipeline::OrderClosureFit& fit) {
  const auto& c = fit.closure;
  const auto& se = fit.summary.standard_error;
  std::printf("\norder closure (%s: wall nucleation screened into the bulk%s) from %zu q6 maps, %ld bins:\n",
              order_closure_form_name(c.form),
              c.form == OrderClosureForm::stress_ratio ? ", ordering where the stress ratio is low" : "",
              fit.scene_rms.size(), fit.summary.n_points);
  for (std::size_t i = 0; i < c.parameter_count(); ++i)
    std::printf("  %-26s %9.4g ± %s\n", kOrderClosureParameters[i], c.*kOrderClosureMembers[i],
                std::isfinite(se[i]) ? std::to_string(se[i]).c_str() : "n/a (at a bound, or no more scenes than free parameters)");
  std::printf("  q6 RMS (in-sample)         %.3f overall;", fit.summary.rms);
  for (std::size_t s = 0; s < fit.scene_rms.size(); ++s)
    std::printf(" %s %.3f", fit.summary.scenes[s].c_str(), fit.scene_rms[s]);
  std::printf("\n");
}

// The nonlocal amplitude (pipeline/nonlocal_amplitude_fit.hpp), in-sample.
void print_nonlocal_amplitude(const pipeline::NonlocalAmplitudeFit& fit) {
  const fitting::NonlocalAmplitude& a = fit.amplitude;
  if (a.ordered)
    std::printf("\nnonlocal amplitude A_d = %.4g ± %.2g, A_o = %.4g ± %.2g (correlation %.2f)", a.value,
                a.standard_error, *a.ordered, a.ordered_standard_error, a.correlation);
  else
    std::printf("\nnonlocal amplitude A = %.4g ± %.2g", a.value, a.standard_error);
  std::printf(" (%s form, %s base) from %ld creeping bins of %zu profile%s (effective %.0f, lag-1 correlation %.2f), "
              "%d nonlocal solves\n",
              io::name_of(a.form), io::name_of(a.base), a.n_points, a.scenes.size(), a.scenes.size() == 1 ? "" : "s",
              a.effective_points, fit.correlation, fit.evaluations);
  std::printf("  RMS ln(v_c/v_DEM) (in-sample) %.3f overall;", a.rms_log_velocity);
  for (std::size_t s = 0; s < fit.scene_rms.size(); ++s) std::printf(" %s %.3f", a.scenes[s].c_str(), fit.scene_rms[s]);
  std::printf("\n");
}

// The amplitude fit's evaluations, one line rewritten in place on a terminal.
std::function<void(const std::string&)> amplitude_progress() {
  if (!isatty(STDERR_FILENO)) return {};
  const auto start = std::chrono::steady_clock::now();
  return [start](const std::string& line) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "\r%s (%.1f s)   ", line.c_str(), elapsed);
  };
}

void run_fit(const FitCommandOptions& options, const Invocation&) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw Error("fit: " + what);
  };
  require(std::isfinite(options.robust_scale) && options.robust_scale >= 0.0,
          "--robust-scale must be a finite number >= 0 (got " + std::to_string(options.robust_scale) + ")");
  require(options.worst >= 0, "--worst must be >= 0 (got " + std::to_string(options.worst) + ")");
  require(std::isfinite(options.check_tolerance) && options.check_tolerance > 0.0,
          "--check-tolerance must be a finite positive number (got " + std::to_string(options.check_tolerance) + ")");
  require(std::isfinite(options.mu_std_floor) && options.mu_std_floor > 0.0 && std::isfinite(options.phi_std_floor) &&
              options.phi_std_floor > 0.0,
          "--mu-std-floor and --phi-std-floor must be finite positive numbers");
  require(options.variance_pool >= 1, "--variance-pool must be >= 1 (got " + std::to_string(options.variance_pool) + ")");
  const OrderClosureForm order_closure_form = parse_order_closure_form(options.order_closure);
  std::vector<std::string> inputs = options.inputs;
  inputs.insert(inputs.end(), options.nonlocal_profiles.begin(), options.nonlocal_profiles.end());
  inputs.push_back(options.fallback);
  io::check_output_file(options.output_path, inputs);
  quiet_solver_logging();  // the fit reports a failed covariance itself ("no standard errors: ...")
  pipeline::RheologyFitSettings settings;
  try {
    settings.nonlocal_form = {io::choice_named<io::NonlocalForm>(options.nonlocal_form),
                              io::choice_named<io::FluidityBase>(options.fluidity_base)};
  } catch (const Error& e) {
    throw Error(std::string("fit: --nonlocal-form / --fluidity-base: ") + e.what(), ErrorKind::bad_input);
  }
  try {
    settings.nonlocal_form.amplitude = fitting::amplitude_order_form_named(options.amplitude_form);
  } catch (const Error& e) {
    throw Error(std::string("fit: --nonlocal-amplitude-form: ") + e.what(), ErrorKind::bad_input);
  }
  FitOptions& fit_options = settings.fit;
  fit_options.shared = parse_shared_parameters(options.share);
  fit_options.robust = parse_robust_loss(options.robust);
  fit_options.robust_scale = options.robust_scale;
  fit_options.mu_std_floor = options.mu_std_floor;
  fit_options.phi_std_floor = options.phi_std_floor;
  fit_options.variance_pool = static_cast<std::size_t>(options.variance_pool);
  fit_options.covariance = parse_covariance_scaling(options.covariance);
  validate(options.rules);
  settings.rules = options.rules;
  settings.min_bins = fit_options.min_points;
  if (options.no_nonlocal && (!options.nonlocal_profiles.empty() || options.amplitude_form != "uniform"))
    throw Error("fit: --nonlocal-profiles and --nonlocal-amplitude-form shape the nonlocal amplitude's fit, which "
                "--no-nonlocal skips");
  // More beds to calibrate A on: steady ones only (a bed still compacting creeps faster than its
  // steady state).
  std::vector<io::Profiles> beds;
  for (const std::string& path : options.nonlocal_profiles) {
    beds.push_back(io::read_profiles(path));
    if (beds.back().steady_state != io::SteadyState::reached)
      throw Error("fit: --nonlocal-profiles " + path + " is not a steady state; its creep cannot calibrate A",
                  ErrorKind::bad_input);
    if (!beds.back().mean.count("q6"))
      throw Error("fit: --nonlocal-profiles " + path + " has no q6 map, which the prediction of its bed needs",
                  ErrorKind::bad_input);
  }
  for (const io::Profiles& bed : beds) settings.creep_profiles.push_back(&bed);
  settings.creep_sources = options.nonlocal_profiles;
  const pipeline::TrainingData data =
      pipeline::read_training_data(options.inputs, parse_friction_measure(options.measure));

  const BinSelection selection = select_bins(data.bins, settings.rules);
  print_selection(selection, settings.rules, options.inputs.size());
  if (!options.fallback.empty()) settings.fallback = read_rheology_file(options.fallback);
  settings.fit_nonlocal_amplitude = !options.no_nonlocal;
  settings.order_closure_form = order_closure_form;
  try {
    settings.lateral_stress_form = lateral_stress_form_named(options.lateral_stress_form);
  } catch (const Error& e) {
    throw Error(std::string("fit: --lateral-stress-form: ") + e.what(), ErrorKind::bad_input);
  }
  settings.progress = amplitude_progress();
  const pipeline::RheologyFitResult fit = pipeline::fit_rheology_file(selection, data, settings);
  if (settings.progress && fit.nonlocal_amplitude) std::fprintf(stderr, "\n");

  const std::array<const FitData*, 2> state_bins = {&selection.disordered, &selection.ordered};
  for (std::size_t s = 0; s < 2; ++s)
    if (fit.sources[s] == pipeline::StateSource::fallback)
      std::printf("%s: %zu bins, fewer than a fit needs (%zu): parameters from %s\n", fit.states[s].name.c_str(),
                  state_bins[s]->size(), settings.min_bins, options.fallback.c_str());
  if (const auto& w = fit.file.wall_friction_ratio)
    std::printf("wall friction (continuum measure): mu_w = %.3f ± %.3f times mu_pw, from %zu sliding wall bins "
                "(%zu with tau_w from the wall contacts, the others extrapolated wall-column stress)\n",
                w->value, w->standard_error, w->n_bins, w->n_contact_bins);
  if (const auto& law = fit.file.rheology.lateral_stress_ratio) {
    const WallFrictionRatio& f = *fit.file.wall_sliding_fraction;
    const auto se = [&](int i) { return std::sqrt(law->covariance(i, i)); };
    std::printf("wall law that follows the flow (wall_law = \"lateral_stress\"): tau_w = mu_pw f K* P, f = %.3f ± %.3f "
                "(%zu wall bins); K* (%s, %zu bulk bins, I %.3g-%.3g, rms %.3f): ",
                f.value, f.standard_error, f.n_bins, name_of(law->form), law->n_bins, law->I_min, law->I_max, law->rms);
    if (law->form == LateralStressForm::linear_I)
      std::printf("%.3f ± %.3f %+.3f ± %.3f I\n", law->k[0], se(0), law->k[1], se(1));
    else
      std::printf("disordered %.3f ± %.3f %+.3f ± %.3f I, ordered %.3f ± %.3f %+.3f ± %.3f I\n", law->k[0], se(0),
                  law->k[1], se(1), law->k[2], se(2), law->k[3], se(3));
  } else if (!fit.lateral_stress_note.empty()) {
    std::printf("wall law that follows the flow: not fitted (%s)\n", fit.lateral_stress_note.c_str());
  }
  print_table({fit.states.begin(), fit.states.end()});
  if (const auto& closure = fit.order_closure) print_order_closure(*closure);
  if (const auto& amplitude = fit.nonlocal_amplitude) print_nonlocal_amplitude(*amplitude);
  else if (!options.no_nonlocal)
    std::printf("\nnonlocal amplitude: no steady profile has %zu creeping bins; the file keeps none (A = %g, the "
                "glass-bead calibration, unless a scene sets one)\n",
                pipeline::kMinCreepingBins, fitting::kGlassBeadAmplitude);
  if (options.check)
    print_check(check_model(fit.file.rheology, selection.flowing, options.check_tolerance, std::size_t(options.worst)));
  write_rheology_file(options.output_path, fit.file);
  std::printf("\nwrote %s\n", options.output_path.c_str());
}

}  // namespace

void add_fit_command(CLI::App& app, const Invocation& invocation) {
  auto o = std::make_shared<FitCommandOptions>();
  CLI::App* fit = app.add_subcommand("fit", "Fit the mu(I) and phi(I) rheology of the ordered and disordered regions");
  fit->add_option("profiles", o->inputs, "Profiles files (HDF5) or CSV files (I,mu,phi,q6[,mu_std,phi_std])")
      ->required();
  fit->add_option("-o,--output", o->output_path, "Rheology file to write (JSON)")->required();
  fit->add_option("--disordered-q6-max", o->rules.disordered_q6_max, "Disordered bins have q6 below this")
      ->capture_default_str();
  fit->add_option("--ordered-q6-min", o->rules.ordered_q6_min, "Ordered bins have q6 above this")->capture_default_str();
  fit->add_option("--I-floor", o->rules.I_floor, "Bins with I below this are not flowing (the fixed bed)")
      ->capture_default_str();
  fit->add_option("--base-exclusion", o->rules.base_exclusion, "Drop bins whose centre is closer than this to the base y = 0")
      ->capture_default_str();
  fit->add_option("--surface-exclusion", o->rules.surface_exclusion,
                  "Drop bins whose centre is closer than this to the free surface")
      ->capture_default_str();
  fit->add_option("--wall-exclusion", o->rules.wall_exclusion,
                  "Drop bins whose centre is closer than this to a sidewall (the ordered state without its wall layers)")
      ->capture_default_str();
  fit->add_option("--share", o->share, "Parameters fitted jointly for both states, e.g. I0,b (default: none)");
  fit->add_option("--robust", o->robust, "Robust loss: none, huber or cauchy")->capture_default_str();
  fit->add_option("--robust-scale", o->robust_scale,
                  "Robust loss scale in standard deviations (0: Huber 1.345, Cauchy 2.385)")
      ->capture_default_str();
  fit->add_option("--mu-std-floor", o->mu_std_floor, "Weights are 1/max(pooled mu_std, this)")->capture_default_str();
  fit->add_option("--phi-std-floor", o->phi_std_floor, "Weights are 1/max(pooled phi_std, this)")->capture_default_str();
  fit->add_option("--variance-pool", o->variance_pool,
                  "Each bin's variance is the mean std^2 of this many bins of its state and input nearest in I "
                  "(1: its own std)")
      ->capture_default_str();
  fit->add_option("--covariance", o->covariance,
                  "scaled: standard errors scaled by the reduced chi-square; absolute: std taken as the true sigma")
      ->capture_default_str();
  fit->add_option("--measure", o->measure,
                  "Friction measure: invariant (mu = |tau|/P, the paper's) or continuum (the continuum closure's "
                  "|(sxy, sxz)|/P_hydrostatic and its I; use it for predictions)")
      ->capture_default_str();
  fit->add_option("--fallback", o->fallback,
                  "Rheology file (JSON) whose parameters a state with too few bins takes, e.g. the paper's Table I");
  fit->add_flag("--check", o->check, "Compare the fitted q6-weighted model with every flowing bin");
  fit->add_option("--check-tolerance", o->check_tolerance, "Relative tolerance of the model check")->capture_default_str();
  fit->add_option("--worst", o->worst, "Number of worst bins the model check lists")->capture_default_str();
  fit->add_flag("--no-nonlocal", o->no_nonlocal,
                "Do not fit the nonlocal amplitude A to the profiles' creeping beds (one nonlocal solve per scene and "
                "evaluation)");
  fit->add_option("--nonlocal-form", o->nonlocal_form,
                  "The fluidity equation A is fitted with: steady or dynamic (its steady states)")
      ->capture_default_str();
  fit->add_option("--fluidity-base", o->fluidity_base, "The fluidity at the base A is fitted with: zero_flux or no_fluidity")
      ->capture_default_str();
  fit->add_option("--nonlocal-profiles", o->nonlocal_profiles,
                  "More steady profiles (HDF5) whose creeping beds A is fitted to, under the laws fitted to the inputs: "
                  "later states of the input flows (each flow gives its latest state's bed) or other scenes");
  fit->add_option("--nonlocal-amplitude-form", o->amplitude_form,
                  "uniform (one A) or linear_q6 (an A per state, interpolated in q6 like the local laws)")
      ->capture_default_str();
  fit->add_option("--order-closure", o->order_closure,
                  "The order closure's form: stress_ratio (the bulk orders where the flow's stress ratio is low) or "
                  "wall_nucleation (order from the sidewalls only)")
      ->capture_default_str();
  fit->add_option("--lateral-stress-form", o->lateral_stress_form,
                  "The bulk's lateral stress ratio K* = -szz/P the lateral_stress wall law uses: linear_I (one line "
                  "in I) or linear_I_q6 (a line per state, interpolated in q6)")
      ->capture_default_str();
  fit->callback([o, invocation] { run_fit(*o, invocation); });
}

}  // namespace granflow::cli
