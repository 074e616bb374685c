// granflow demo: the whole pipeline on the shipped data, with no arguments.
//   1. fit the ordered and disordered rheology to every steady shipped DEM profile (data/profiles), in
//      both friction measures (fitting/friction_measure.hpp): the paper's invariant μ = |τ|/P and
//      the continuum closure's; a state with too few bins in the shipped data takes the paper's
//      Table I values, and the table says so;
//   2. print the invariant fit beside the paper's Table I, and the continuum fit;
//   3. predict each shipped profile's own scene with its q6 map and compare with the DEM — with
//      the continuum fit, the invariant fit and Table I — and, with the continuum fit, the held-out
//      scenes of data/profiles/validation that no fit has seen, and each steady profile (training
//      and held out) with the fit to the others (leave-one-out);
//   4. draw the paper's figures and the runs' flow histories into ./granflow-demo and say where.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "figures.hpp"
#include "granflow/fitting/bin_selection.hpp"
#include "granflow/fitting/profile_data.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/fitting/rheology_fit.hpp"
#include "granflow/fitting/wall_friction.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/profiles_file.hpp"
#include "validation_run.hpp"

namespace granflow::cli {
namespace {

// The continuum field of a validation for the figures (none where no steady state was found).
const io::Field* prediction_of(const ValidationRun& run) { return run.failure.empty() ? &run.prediction.field : nullptr; }

namespace fs = std::filesystem;

// Where the shipped data live: GRANFLOW_DATA if set, else the source tree's data/.
fs::path data_folder() {
  if (const char* env = std::getenv("GRANFLOW_DATA")) return env;
  return GRANFLOW_SOURCE_DATA;
}

// The profiles files directly in folder, sorted.
std::vector<fs::path> profiles_in(const fs::path& folder) {
  std::vector<fs::path> paths;
  if (fs::is_directory(folder))
    for (const auto& e : fs::directory_iterator(folder))
      if (e.path().extension() == ".h5") paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());
  return paths;
}

struct StateResult {
  fitting::RheologyParameters parameters;
  std::array<double, 6> standard_error;
  std::size_t n_points = 0;
  bool fitted = false;
};

// A state is fitted only with enough bins to determine its six parameters from more than noise.
constexpr std::size_t kDemoMinBins = 20;


StateResult from_fit(const fitting::StateFit& fit) {
  return {fit.parameters, fit.standard_error, fit.n_points, true};
}

StateResult from_paper(const fitting::RheologyParameters& paper, std::size_t n_points) {
  StateResult r{paper, {}, n_points, false};
  r.standard_error.fill(NAN);
  return r;
}

// Both states fitted in one friction measure, sharing I0 and b as `make rheology` does (Table I
// has them equal; the ordered bins alone do not determine them); a state with too few bins takes
// the paper's values. With the continuum measure, the walls' effective friction comes along.
struct MeasureFit {
  fitting::FrictionMeasure measure;
  fitting::BinSelection selection;
  StateResult dis, ord;
  fitting::RheologyFile rheology;
};

MeasureFit fit_measure(fitting::FrictionMeasure measure, const std::vector<io::Profiles>& runs,
                       const std::vector<fs::path>& paths, const fitting::Rheology& paper) {
  fitting::FitData bins;
  fitting::WallBins wall;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (runs[r].steady_state != io::SteadyState::reached) continue;  // transients are not rheology
    fitting::FitData more = fitting::profile_bins(runs[r], paths[r].string(), measure);
    bins.insert(bins.end(), more.begin(), more.end());
    if (measure == fitting::FrictionMeasure::continuum) wall.add(runs[r], paths[r].string());
  }
  MeasureFit f{measure, fitting::select_bins(bins, fitting::SelectionRules{}), {}, {}, {}};
  const bool fit_dis = f.selection.disordered.size() >= kDemoMinBins, fit_ord = f.selection.ordered.size() >= kDemoMinBins;
  std::vector<fitting::FitGroup> groups;
  if (fit_dis) groups.push_back({"disordered", f.selection.disordered});
  if (fit_ord) groups.push_back({"ordered", f.selection.ordered});
  fitting::FitOptions options;
  if (groups.size() == 2) options.shared = {fitting::Parameter::I0, fitting::Parameter::b};
  std::vector<fitting::StateFit> fits = groups.empty() ? std::vector<fitting::StateFit>{} : fitting::fit_rheology(groups, options);
  f.dis = fit_dis ? from_fit(fits.front()) : from_paper(paper.disordered, f.selection.disordered.size());
  f.ord = fit_ord ? from_fit(fits.back()) : from_paper(paper.ordered, f.selection.ordered.size());
  f.rheology.rheology = {f.dis.parameters, f.ord.parameters};
  f.rheology.measure = measure;
  if (!(f.rheology.rheology.ordered.q6 > f.rheology.rheology.disordered.q6)) f.rheology.rheology.ordered.q6 = paper.ordered.q6;
  if (!wall.wall_stress.empty()) f.rheology.wall_friction_ratio = fitting::wall_friction_ratio(wall);
  return f;
}

void print_comparison(const char* title, const StateResult& dis, const StateResult& ord, const fitting::Rheology& paper) {
  std::printf("\n%s\n", title);
  std::printf("%-11s %-6s %5s", "state", "source", "n");
  for (fitting::Parameter p : fitting::kParameters) std::printf(" %-15s", fitting::parameter_name(p));
  std::printf(" %-6s\n", "q6");
  auto row = [](const char* state, const StateResult& s, const fitting::RheologyParameters& table) {
    std::printf("%-11s %-6s %5zu", state, s.fitted ? "fit" : "paper*", s.n_points);
    for (std::size_t i = 0; i < fitting::kParameters.size(); ++i) {
      char cell[32];
      double v = fitting::value_of(s.parameters, fitting::kParameters[i]);
      if (std::isfinite(s.standard_error[i])) std::snprintf(cell, sizeof cell, "%.3f±%.3f", v, s.standard_error[i]);
      else std::snprintf(cell, sizeof cell, "%.3f", v);
      std::printf(" %-15s", cell);
    }
    std::printf(" %-6.3f\n", s.parameters.q6);
    std::printf("%-11s %-6s %5s", "", "paper", "");
    for (fitting::Parameter p : fitting::kParameters) std::printf(" %-15.3f", fitting::value_of(table, p));
    std::printf(" %-6.3f\n", table.q6);
  };
  row("disordered", dis, paper.disordered);
  row("ordered", ord, paper.ordered);
  if (!dis.fitted || !ord.fitted)
    std::printf("* too few bins of this state in the shipped data to fit (%zu needed): the paper's values are used\n",
                kDemoMinBins);
}

void run_demo() {
  const fs::path data = data_folder();
  const fs::path out = fs::absolute("granflow-demo");
  fitting::RheologyFile paper = fitting::read_rheology_file((data / "rheology/mandal_khakhar_table1.json").string());
  fitting::quiet_solver_logging();
  std::vector<fs::path> paths = profiles_in(data / "profiles");
  std::printf("granflow demo — DEM profiles → fitted q6-weighted rheology → continuum prediction → comparison\n");
  if (paths.empty()) throw Error("demo: no profiles under " + (data / "profiles").string());
  std::vector<io::Profiles> runs;
  for (const fs::path& p : paths) {
    runs.push_back(io::read_profiles(p.string()));
    std::printf("  %s: N = %lld, beta = %g, mu_pw = %g, %lld sets of %g, steady state %s\n", p.filename().c_str(),
                static_cast<long long>(runs.back().scene.particles.count), runs.back().scene.channel.inclination_deg,
                runs.back().scene.channel.wall_friction, static_cast<long long>(runs.back().scene.run.sets),
                runs.back().scene.run.set_time, io::steady_state_text(runs.back().steady_state.value()).c_str());
  }

  // 1–2. The fits, the paper's measure beside the paper.
  const fitting::SelectionRules rules;
  const MeasureFit invariant = fit_measure(fitting::FrictionMeasure::invariant, runs, paths, paper.rheology);
  const MeasureFit continuum = fit_measure(fitting::FrictionMeasure::continuum, runs, paths, paper.rheology);
  const fitting::BinSelection& selection = invariant.selection;
  std::printf("\nbins: %zu, flowing %zu, disordered (q6 < %g) %zu, ordered (q6 > %g) %zu\n", selection.total,
              selection.flowing.size(), rules.disordered_q6_max, selection.disordered.size(), rules.ordered_q6_min,
              selection.ordered.size());
  print_comparison("rheology, invariant measure mu = |tau|/P (the paper's): fitted to the shipped DEM profiles "
                   "(± one standard error) beside the paper's Table I",
                   invariant.dis, invariant.ord, paper.rheology);
  print_comparison("rheology, continuum measure mu = |(sxy, sxz)|/P_hydrostatic (what the continuum closure "
                   "relates; used for the predictions)",
                   continuum.dis, continuum.ord, paper.rheology);
  if (continuum.rheology.wall_friction_ratio)
    std::printf("wall friction, continuum measure: mu_w = %.3f ± %.3f times mu_pw (%zu sliding wall bins, %zu with "
                "tau_w from the wall contacts)\n",
                continuum.rheology.wall_friction_ratio->value, continuum.rheology.wall_friction_ratio->standard_error,
                continuum.rheology.wall_friction_ratio->n_bins, continuum.rheology.wall_friction_ratio->n_contact_bins);

  // 3. Predict each profile's scene and compare.
  auto validate_each = [](const char* title, const std::vector<io::Profiles>& profiles,
                          const std::vector<fs::path>& files, const fitting::RheologyFile& rheology) {
    std::printf("\n%s\n", title);
    std::vector<std::pair<std::string, ValidationRun>> v;
    for (std::size_t r = 0; r < profiles.size(); ++r)
      v.emplace_back(files[r].stem().string(), validate_profiles_in_table(profiles[r], rheology, files[r].string()));
    print_validation_table(v);
    return v;
  };
  auto validate_all = [&](const char* title, const fitting::RheologyFile& rheology) {
    return validate_each(title, runs, paths, rheology);
  };
  const auto validations =
      validate_all("validation: each shipped scene predicted with the continuum-measure fit and its own q6 map",
                   continuum.rheology);
  // Scenes no fit has seen (data/profiles/validation): the out-of-sample check.
  const std::vector<fs::path> held_out = profiles_in(data / "profiles/validation");
  std::vector<io::Profiles> held_out_runs;
  for (const fs::path& p : held_out) held_out_runs.push_back(io::read_profiles(p.string()));
  std::vector<std::pair<std::string, ValidationRun>> held_out_validations;
  if (!held_out.empty()) {
    held_out_validations =
        validate_each("validation on held-out scenes (data/profiles/validation, not in any fit), continuum-measure fit",
                      held_out_runs, held_out, continuum.rheology);
  }
  // Leave-one-out over every steady shipped profile, training and held out: each predicted by the
  // continuum fit to all the other ones — how well one global rheology and wall ratio carry to a
  // scene they were not fitted to.
  std::vector<const io::Profiles*> steady;
  std::vector<fs::path> steady_paths;
  using ProfileSet = std::pair<const std::vector<io::Profiles>*, const std::vector<fs::path>*>;
  for (const auto& [set, files] : {ProfileSet{&runs, &paths}, ProfileSet{&held_out_runs, &held_out}})
    for (std::size_t r = 0; r < set->size(); ++r)
      if ((*set)[r].steady_state == io::SteadyState::reached)
        steady.push_back(&(*set)[r]), steady_paths.push_back((*files)[r]);
  if (steady.size() >= 3) {
    std::printf("\nleave-one-out: each steady shipped scene predicted with the continuum-measure fit to the others\n");
    std::vector<std::pair<std::string, ValidationRun>> v;
    for (std::size_t left_out = 0; left_out < steady.size(); ++left_out) {
      std::vector<io::Profiles> others;
      std::vector<fs::path> other_paths;
      for (std::size_t r = 0; r < steady.size(); ++r)
        if (r != left_out) others.push_back(*steady[r]), other_paths.push_back(steady_paths[r]);
      const MeasureFit fit = fit_measure(fitting::FrictionMeasure::continuum, others, other_paths, paper.rheology);
      v.emplace_back(steady_paths[left_out].stem().string(),
                     validate_profiles_in_table(*steady[left_out], fit.rheology, steady_paths[left_out].string()));
    }
    print_validation_table(v);
  }
  validate_all("the same with the invariant-measure fit (the paper's mu, used as if it were the closure's)",
               invariant.rheology);
  validate_all("the same with the paper's Table I rheology (mu_w = mu_pw)", paper);

  // 4. Figures.
  std::vector<ProfileRun> series;
  for (std::size_t r = 0; r < runs.size(); ++r)
    series.push_back({run_label(runs[r]), &runs[r], prediction_of(validations[r].second)});
  // Fig. 3 over every shipped steady scene, the held-out ones with their out-of-sample predictions.
  std::vector<ProfileRun> all_series = series;
  for (std::size_t r = 0; r < held_out_runs.size(); ++r)
    all_series.push_back({run_label(held_out_runs[r]) + " (held out)", &held_out_runs[r],
                          prediction_of(held_out_validations[r].second)});
  std::vector<std::string> figures = {centreline_profiles_figure(all_series, out.string())};
  // Figs. 5 and 6 in both measures: the paper's, and the one the predictions use.
  for (const MeasureFit* fit : {&invariant, &continuum}) {
    std::vector<RheologyPoint> points;
    for (const fitting::FitBin& b : fit->selection.flowing) points.push_back({b.I, b.mu, b.phi, b.q6});
    figures.push_back(rheology_figure(points, fit->rheology.rheology, fit->measure, rules.disordered_q6_max,
                                      rules.ordered_q6_min, out.string()));
    figures.push_back(parity_figure(points, fit->rheology.rheology, fit->measure, rules.disordered_q6_max,
                                    rules.ordered_q6_min, out.string()));
  }
  for (std::size_t r = 0; r < runs.size(); ++r)
    figures.push_back(cross_section_figure(series[r], out.string(), "cross_section_" + paths[r].stem().string()));
  // The flow histories of the shipped runs that kept one: steady when, and averaged over what.
  std::vector<HistoryRun> histories;
  for (const auto* set : {&runs, &held_out_runs})
    for (const io::Profiles& p : *set)
      if (HistoryRun h = history_run(p); !h.time.empty()) histories.push_back(std::move(h));
  if (!histories.empty()) figures.push_back(history_figure(histories, out.string()));
  std::printf("\nfigures (PNG, with their gnuplot scripts) in %s:\n", out.c_str());
  for (const auto& f : figures) std::printf("  %s\n", fs::path(f).filename().c_str());
}

}  // namespace

void add_demo_command(CLI::App& app, const Invocation&) {
  CLI::App* demo = app.add_subcommand("demo", "Run the whole pipeline on the shipped data (no arguments)");
  demo->callback([] { run_demo(); });
}

}  // namespace granflow::cli
