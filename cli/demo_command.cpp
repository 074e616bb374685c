// granflow demo [--report FILE.md] [--readme README.md]: the whole pipeline on the shipped data.
//   1. read the shipped data set (pipeline/shipped_data.hpp): the training profiles and the
//      held-out ones;
//   2. fit the ordered and disordered rheology to the steady training profiles in both friction
//      measures (fitting/friction_measure.hpp), the paper's invariant μ = |τ|/P and the continuum
//      closure's, with the demo's rules (pipeline/rheology_from_data.hpp): a state needs 20 bins,
//      else it takes the paper's Table I values and the table says so; I0 and b shared;
//   3. print the invariant fit beside the paper's Table I, and the continuum fit;
//   4. predict each training profile's own scene with its q6 map and compare with the DEM — with
//      the continuum fit, the invariant fit and Table I — and, with the continuum fit, the
//      held-out scenes that no fit has seen, the later steady states of the shipped flows
//      (data/profiles/later, held out in time), and each steady profile (training and held out) with
//      the fit to the others (pipeline/leave_one_out.hpp), once with its own q6 map and once from
//      its scene alone (the order closure, with the prediction band); every steady scene with the
//      nonlocal rheology beside the local one (A fitted to each training flow's latest steady bed), and
//      leave-one-scene-out with it over the scenes with a creeping bed; and the leave-one-scene-out
//      with the lateral stress wall law (K* and the sliding fraction fitted to the others) beside
//      the constant ratio, with the DEM's q6 maps and from the scene alone;
//   5. the reference paper's claims one by one, each with its number on the shipped DEM data,
//      each flow's latest steady state (pipeline/paper_claims.hpp); and the steady states of order
//      and flow of the disordered end case over β from its scene alone, one or two
//      (pipeline/order_steady_state_scan.hpp);
//   6. draw the paper's figures and the runs' flow histories into ./granflow-demo;
//   7. with --report, write every table of 1–5 into a markdown report; with --readme, the summary
//      of the in-sample and held-out validations, the scene-alone table, the wall-law table, the
//      nonlocal table and the claims table into the document's generated blocks.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "commands.hpp"
#include "demo_report.hpp"
#include "figures.hpp"
#include "granflow/fitting/model_check.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/io/atomic_file.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/output_path.hpp"
#include "granflow/io/provenance.hpp"
#include "granflow/io/scene_comparison.hpp"
#include "granflow/pipeline/leave_one_out.hpp"
#include "granflow/pipeline/nonlocal_amplitude_fit.hpp"
#include "granflow/pipeline/order_steady_state_scan.hpp"
#include "granflow/pipeline/paper_claims.hpp"
#include "granflow/pipeline/rheology_from_data.hpp"
#include "granflow/pipeline/shipped_data.hpp"
#include "table_cell.hpp"
#include "validation_table.hpp"

namespace granflow::cli {
namespace {

namespace fs = std::filesystem;
using pipeline::NamedValidation;

// Where the shipped data live: GRANFLOW_DATA if set, else the source tree's data/.
fs::path data_folder() {
  if (const char* env = std::getenv("GRANFLOW_DATA")) return env;
  return GRANFLOW_SOURCE_DATA;
}

// The continuum field of a validation for the figures (none where no steady state was found).
const io::Field* prediction_of(const pipeline::ValidationRun& run) {
  return run.failure.empty() ? &run.prediction.field : nullptr;
}

void print_comparison(std::FILE* out, const pipeline::ProfilesFit& fit, const fitting::Rheology& paper) {
  std::fprintf(out, "%-11s %-6s %5s", "state", "source", "n");
  for (fitting::Parameter p : fitting::kParameters) std::fprintf(out, " %-15s", fitting::parameter_name(p));
  std::fprintf(out, " %-6s\n", "q6");
  const std::array<std::size_t, 2> selected = {fit.selection.disordered.size(), fit.selection.ordered.size()};
  const std::array<const fitting::RheologyParameters*, 2> table = {&paper.disordered, &paper.ordered};
  bool any_from_paper = false;
  for (std::size_t s = 0; s < 2; ++s) {
    const fitting::StateFit& state = fit.result.states[s];
    const bool fitted = fit.result.sources[s] == pipeline::StateSource::fitted;
    any_from_paper = any_from_paper || !fitted;
    std::fprintf(out, "%-11s %-6s %5zu", state.name.c_str(), fitted ? "fit" : "paper*", fitted ? state.n_points : selected[s]);
    for (std::size_t i = 0; i < fitting::kParameters.size(); ++i) {
      char cell[32];
      double v = fitting::value_of(state.parameters, fitting::kParameters[i]);
      if (std::isfinite(state.standard_error[i])) std::snprintf(cell, sizeof cell, "%.3f±%.3f", v, state.standard_error[i]);
      else std::snprintf(cell, sizeof cell, "%.3f", v);
      std::fprintf(out, " %-15s", cell);
    }
    std::fprintf(out, " %-6.3f\n", state.parameters.q6);
    std::fprintf(out, "%-11s %-6s %5s", "", "paper", "");
    for (fitting::Parameter p : fitting::kParameters) std::fprintf(out, " %-15.3f", fitting::value_of(*table[s], p));
    std::fprintf(out, " %-6.3f\n", table[s]->q6);
  }
  if (any_from_paper)
    std::fprintf(out, "* too few bins of this state in the shipped data to fit (%zu needed): the paper's values are used\n",
                 pipeline::kShippedMinBins);
}

// "N = 4500, Lx = 10, β = 28°, μpw = 0.15" for the tables; where the shipped data hold several
// profiles of that flow (io::same_flow), which sets of the run this one averages: ", sets 21–25".
std::string scene_cell(const io::Profiles& profile, const std::vector<const io::Profiles*>& shipped) {
  const io::Scene& scene = profile.scene;
  char text[128];
  int n = std::snprintf(text, sizeof text, "N = %lld, Lx = %g, β = %g°, μpw = %g",
                        static_cast<long long>(scene.particles.count), scene.channel.length,
                        scene.channel.inclination_deg, scene.channel.wall_friction);
  const auto twins = std::count_if(shipped.begin(), shipped.end(),
                                   [&](const io::Profiles* p) { return io::same_flow(p->scene, scene); });
  if (twins > 1) {
    std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n), ", sets %g–%g", profile.measured("first_set", 1.0),
                  profile.measured("last_set", static_cast<double>(scene.run.sets)));
  }
  return text;
}

// The README's results table: the in-sample rows (the scenes the fit saw), the held-out ones and
// the later steady states of the shipped flows; `flows` is every shipped profile (for the labels).
std::string summary_table(const std::vector<NamedValidation>& in_sample, const std::vector<const io::Profiles*>& training,
                          const std::vector<NamedValidation>& held_out, const std::vector<const io::Profiles*>& held_out_profiles,
                          const std::vector<NamedValidation>& later, const std::vector<const io::Profiles*>& later_profiles,
                          const std::vector<const io::Profiles*>& flows) {
  std::string md = "| set | scene | vx L2 | centre-line L2 | flow-rate error | fixed bed DEM / continuum |\n"
                   "|---|---|---|---|---|---|\n";
  auto rows = [&](const char* set, const std::vector<NamedValidation>& v, const std::vector<const io::Profiles*>& p) {
    for (std::size_t r = 0; r < v.size(); ++r) {
      if (p[r]->steady_state != io::SteadyState::reached) continue;  // a transient is not a test
      char line[256];
      const auto& rep = v[r].run.report;
      if (!v[r].run.failure.empty())
        std::snprintf(line, sizeof line, "| %s | %s | no steady state | | | |\n", set, scene_cell(*p[r], flows).c_str());
      else
        std::snprintf(line, sizeof line, "| %s | %s | %.1f %% | %.1f %% | %+.1f %% | %.2f / %.2f |\n", set,
                      scene_cell(*p[r], flows).c_str(), 100 * rep.vx_rel_l2, 100 * rep.centreline_rel_l2,
                      100 * rep.flow_rate_rel_error, rep.fixed_bed_dem, rep.fixed_bed_continuum);
      md += line;
    }
  };
  rows("in-sample", in_sample, training);
  rows("held out", held_out, held_out_profiles);
  rows("held out, later state", later, later_profiles);
  return md;
}

// The README's prediction table: every steady scene held out of the fit, predicted once with its
// own DEM q6 map and once from its scene file alone (the order closure).
std::string scene_alone_table(const std::vector<NamedValidation>& with_dem_map,
                              const std::vector<NamedValidation>& scene_alone,
                              const std::vector<const io::Profiles*>& profiles,
                              const std::vector<const io::Profiles*>& flows) {
  std::string md = "| scene (held out) | flow-rate error, DEM q6 map | flow-rate error, scene alone | σ_Q (fit), "
                   "scene alone | DEM within 2σ | vx L2, scene alone | q6 RMS, scene alone | fixed bed DEM / scene "
                   "alone |\n|---|---|---|---|---|---|---|---|\n";
  int within = 0, banded = 0;
  for (std::size_t r = 0; r < scene_alone.size(); ++r) {
    char line[320];
    const auto& dem = with_dem_map[r].run;
    const auto& alone = scene_alone[r].run;
    if (!dem.failure.empty() || !alone.failure.empty())
      std::snprintf(line, sizeof line, "| %s | no steady state | | | | | | |\n", scene_cell(*profiles[r], flows).c_str());
    else
      std::snprintf(line, sizeof line, "| %s | %+.1f %% | %+.1f %% | %s | %s | %.1f %% | %.3f | %.2f / %.2f |\n",
                    scene_cell(*profiles[r], flows).c_str(), 100 * dem.report.flow_rate_rel_error,
                    100 * alone.report.flow_rate_rel_error,
                    (table_cell(100 * alone.flow_rate_continuum_std / alone.report.flow_rate_dem, "%.1f") + " %").c_str(),
                    !alone.flow_rate_within_2sigma ? "" : *alone.flow_rate_within_2sigma ? "yes" : "no",
                    100 * alone.report.vx_rel_l2, alone.report.q6_rms, alone.report.fixed_bed_dem,
                    alone.report.fixed_bed_continuum);
    md += line;
    if (alone.flow_rate_within_2sigma) ++banded, within += *alone.flow_rate_within_2sigma ? 1 : 0;
  }
  md += "\nCalibration of the band: the DEM's flow rate lies within 2σ (the band's σ and the DEM's own set error in "
        "quadrature) on " + std::to_string(within) + " of " + std::to_string(banded) + " held-out scenes.\n";
  return md;
}

// The README's wall-law table: every steady scene held out of the fit, its flow-rate error with
// the constant wall ratio and with the lateral stress wall law, with its DEM q6 map and from its
// scene alone; the last row the mean |error| of each column.
std::string wall_law_table(const std::vector<NamedValidation>& constant_dem, const std::vector<NamedValidation>& constant_alone,
                           const std::vector<NamedValidation>& lateral_dem, const std::vector<NamedValidation>& lateral_alone,
                           const std::vector<const io::Profiles*>& profiles, const std::vector<const io::Profiles*>& flows) {
  std::string md = "| scene (held out) | DEM q6 map: constant ratio | DEM q6 map: lateral stress | scene alone: constant "
                   "ratio | scene alone: lateral stress |\n|---|---|---|---|---|\n";
  const std::array<const std::vector<NamedValidation>*, 4> columns = {&constant_dem, &lateral_dem, &constant_alone,
                                                                      &lateral_alone};
  std::array<double, 4> sum{};
  std::array<int, 4> counted{};
  for (std::size_t r = 0; r < profiles.size(); ++r) {
    md += "| " + scene_cell(*profiles[r], flows);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const pipeline::ValidationRun& run = (*columns[c])[r].run;
      if (!run.failure.empty()) {
        md += " | no steady state";
        continue;
      }
      md += " | " + table_cell(100 * run.report.flow_rate_rel_error, "%+.1f") + " %";
      sum[c] += std::abs(run.report.flow_rate_rel_error), ++counted[c];
    }
    md += " |\n";
  }
  md += "| mean \\|error\\|";
  for (std::size_t c = 0; c < columns.size(); ++c) md += " | " + table_cell(100 * sum[c] / std::max(counted[c], 1), "%.1f") + " %";
  return md + " |\n";
}

// The tail columns: vx at 2, 4, 6 d below the DEM's fixed-bed top, DEM / model ("–" where the
// bed is too thin for that depth).
std::string tail_cell(const continuum::ValidationReport& r) {
  std::string cell;
  for (std::size_t t = 0; t < continuum::kTailDepths.size(); ++t) {
    if (t) cell += ", ";
    cell += std::isfinite(r.tail_dem[t]) ? table_cell(r.tail_dem[t], "%.3g") + " / " + table_cell(r.tail_continuum[t], "%.3g")
                                         : std::string("–");
  }
  return cell;
}

// One held-out row of the nonlocal tables: A, the beds, the tail, the flow-rate errors.
std::string held_out_nonlocal_row(const std::string& scene, const pipeline::ValidationRun& l,
                                  const pipeline::ValidationRun& n) {
  char line[400];
  if (!l.failure.empty() || !n.failure.empty())
    std::snprintf(line, sizeof line, "| %s | | no steady state | | |\n", scene.c_str());
  else
    std::snprintf(line, sizeof line, "| %s | %.2f | %.2f / %.2f / %.2f | %s | %+.1f %% / %+.1f %% |\n", scene.c_str(),
                  n.prediction.nonlocal_amplitude, n.report.fixed_bed_dem, l.report.fixed_bed_continuum,
                  n.report.fixed_bed_continuum, tail_cell(n.report).c_str(), 100 * l.report.flow_rate_rel_error,
                  100 * n.report.flow_rate_rel_error);
  return line;
}

// The README's nonlocal tables: every steady scene, local beside nonlocal (the first `training`
// rows are the fit's own scenes, A fitted to each training flow's latest steady bed); then
// leave-one-scene-out over the scenes with a creeping bed, rheology and A fitted to the others.
std::string nonlocal_table(const std::vector<NamedValidation>& local, const std::vector<NamedValidation>& nonlocal,
                           const std::vector<const io::Profiles*>& profiles, std::size_t training,
                           const std::vector<NamedValidation>& local_loo, const std::vector<NamedValidation>& nonlocal_loo,
                           const std::vector<std::size_t>& loo_rows, const std::vector<const io::Profiles*>& flows) {
  std::string md = "| set | scene | A | fixed bed DEM / local / nonlocal | vx at 2, 4, 6 d below the DEM bed, DEM / nonlocal "
                   "| flow-rate error local / nonlocal | vx L2 local / nonlocal |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t r = 0; r < nonlocal.size(); ++r) {
    char line[400];
    const char* set = r < training ? "in-sample" : "held out";
    const auto& l = local[r].run;
    const auto& n = nonlocal[r].run;
    if (!l.failure.empty() || !n.failure.empty())
      std::snprintf(line, sizeof line, "| %s | %s | | no steady state | | | |\n", set, scene_cell(*profiles[r], flows).c_str());
    else
      std::snprintf(line, sizeof line, "| %s | %s | %.2f | %.2f / %.2f / %.2f | %s | %+.1f %% / %+.1f %% | %.1f %% / %.1f %% |\n",
                    set, scene_cell(*profiles[r], flows).c_str(), n.prediction.nonlocal_amplitude, n.report.fixed_bed_dem,
                    l.report.fixed_bed_continuum, n.report.fixed_bed_continuum, tail_cell(n.report).c_str(),
                    100 * l.report.flow_rate_rel_error, 100 * n.report.flow_rate_rel_error, 100 * l.report.vx_rel_l2,
                    100 * n.report.vx_rel_l2);
    md += line;
  }
  md += "\nLeave-one-scene-out over the scenes with a creeping bed (all held out: the rheology and wall ratio fitted "
        "to the other steady scenes, A to the other flows' latest steady beds, the DEM's own q6 map):\n\n"
        "| scene (held out) | A | fixed bed DEM / local / nonlocal | vx at 2, 4, 6 d below the DEM bed, DEM / nonlocal "
        "| flow-rate error local / nonlocal |\n|---|---|---|---|---|\n";
  for (std::size_t r = 0; r < nonlocal_loo.size(); ++r)
    md += held_out_nonlocal_row(scene_cell(*profiles[loo_rows[r]], flows), local_loo[loo_rows[r]].run, nonlocal_loo[r].run);
  return md;
}

// The later states' rows: each flow's latest steady bed held out with its flow's fold.
std::string later_nonlocal_table(const std::vector<pipeline::HeldOutBed>& beds,
                                 const std::vector<const io::Profiles*>& flows) {
  if (beds.empty()) return "";
  std::string md = "\nThe later steady states with a creeping bed, each predicted with its flow's fold above (held "
                   "out: the rheology and c_w from the other scenes, A from the other flows' latest beds):\n\n"
                   "| scene (held out) | A | fixed bed DEM / local / nonlocal | vx at 2, 4, 6 d below the DEM bed, DEM / "
                   "nonlocal | flow-rate error local / nonlocal |\n|---|---|---|---|---|\n";
  for (const pipeline::HeldOutBed& bed : beds)
    md += held_out_nonlocal_row(scene_cell(*bed.target, flows), bed.local.run, bed.nonlocal.run);
  return md;
}

struct DemoOptions {
  std::string report_path, readme_path;
};

// The demo's state from step to step: the shipped data, the two fits, the validations, and every
// table printed so far (the report).
class Demo {
 public:
  explicit Demo(const fs::path& data)
      : paper_(fitting::read_rheology_file((data / "rheology/mandal_khakhar_table1.json").string())),
        shipped_(pipeline::read_shipped_data(data)),
        training_(shipped_.training.pointers()),
        held_out_(shipped_.held_out.pointers()),
        later_(shipped_.later.pointers()),
        flows_(latest_last(shipped_.steady, later_)),
        settings_(pipeline::shipped_fit_settings(paper_, shipped_)) {}

  // 1. What the shipped training data are.
  void describe_data() {
    report_.section("", [&](std::FILE* f) {
      std::fprintf(f, "granflow demo — DEM profiles → fitted q6-weighted rheology → continuum prediction → comparison\n");
      for (std::size_t r = 0; r < training_.size(); ++r) {
        const io::Profiles& p = *training_[r];
        std::fprintf(f, "  %s: N = %lld, beta = %g, mu_pw = %g, %lld sets of %g, steady state %s\n",
                     fs::path(shipped_.training.paths[r]).filename().c_str(),
                     static_cast<long long>(p.scene.particles.count), p.scene.channel.inclination_deg,
                     p.scene.channel.wall_friction, static_cast<long long>(p.scene.run.sets), p.scene.run.set_time,
                     io::steady_state_text(p.steady_state.value()).c_str());
      }
    });
  }

  // 2–3. The fits in both measures, the paper's measure beside the paper.
  void fit_both_measures() {
    invariant_ = fit(fitting::FrictionMeasure::invariant, false);
    continuum_ = fit(fitting::FrictionMeasure::continuum, true);
    report_.section("", [&](std::FILE* f) {
      const fitting::BinSelection& s = invariant_.selection;
      std::fprintf(f, "\nbins: %zu, flowing %zu, disordered (q6 < %g) %zu, ordered (q6 > %g) %zu\n", s.total,
                   s.flowing.size(), settings_.rules.disordered_q6_max, s.disordered.size(),
                   settings_.rules.ordered_q6_min, s.ordered.size());
    });
    report_.section("rheology, invariant measure mu = |tau|/P (the paper's): fitted to the shipped DEM profiles "
                    "(± one standard error) beside the paper's Table I",
                    [&](std::FILE* f) { print_comparison(f, invariant_, paper_.rheology); });
    report_.section("rheology, continuum measure mu = |(sxy, sxz)|/P_hydrostatic (what the continuum closure "
                    "relates; used for the predictions)",
                    [&](std::FILE* f) { print_comparison(f, continuum_, paper_.rheology); });
    if (const auto& a = continuum_.result.file.nonlocal_amplitude)
      report_.section("", [&](std::FILE* f) {
        std::fprintf(f, "nonlocal amplitude, continuum measure: A = %.3f ± %.3f from %ld creeping bins (effective %.0f) "
                        "of %zu bed%s (each training flow's latest steady state); RMS ln(v_c/v_DEM) %.3f (in-sample)\n",
                     a->value, a->standard_error, a->n_points, a->effective_points, a->scenes.size(),
                     a->scenes.size() == 1 ? "" : "s", a->rms_log_velocity);
      });
    if (const auto& w = continuum_.result.file.wall_friction_ratio)
      report_.section("", [&](std::FILE* f) {
        std::fprintf(f, "wall friction, continuum measure: mu_w = %.3f ± %.3f times mu_pw (%zu sliding wall bins, %zu "
                        "with tau_w from the wall contacts)\n",
                     w->value, w->standard_error, w->n_bins, w->n_contact_bins);
      });
  }

  // 4. Each profile's scene predicted and compared: in sample, held out, leave-one-out, and the
  // training scenes with the other two closures.
  void validate() {
    const fitting::RheologyFile& file = continuum_.result.file;
    in_sample_ = pipeline::validate_each(training_, shipped_.training.paths, file);
    table("validation: each shipped scene predicted with the continuum-measure fit and its own q6 map", in_sample_);
    if (!held_out_.empty()) {
      held_out_rows_ = pipeline::validate_each(held_out_, shipped_.held_out.paths, file);
      table("validation on held-out scenes (data/profiles/validation, not in any fit), continuum-measure fit",
            held_out_rows_);
    }
    if (!later_.empty()) {
      later_rows_ = pipeline::validate_each(later_, shipped_.later.paths, file);
      table("validation on later steady states of the shipped flows (data/profiles/later: in no rheology fit; "
            "their creeping beds calibrate the nonlocal A), continuum-measure fit",
            later_rows_);
    }
    if (shipped_.steady.size() >= 3) {
      leave_one_out_dem_ = pipeline::leave_one_out(shipped_.steady, shipped_.steady_paths,
                                                   fitting::FrictionMeasure::continuum, settings_);
      table("leave-one-out: each steady shipped scene predicted with the continuum-measure fit to the others",
            leave_one_out_dem_);
      leave_one_out_closure_ =
          pipeline::leave_one_out(shipped_.steady, shipped_.steady_paths, fitting::FrictionMeasure::continuum,
                                  settings_, {pipeline::OrderSource::closure, true});
      table("leave-one-scene-out from the scene alone: each steady shipped scene predicted with the rheology, wall "
            "ratio and order closure fitted to the others, its q6 map from the closure; ±Q(fit) the prediction "
            "band from the fits' covariance",
            leave_one_out_closure_);
    }
    validate_nonlocal(file);
    compare_wall_laws();
    table("the same with the invariant-measure fit (the paper's mu, used as if it were the closure's)",
          pipeline::validate_each(training_, shipped_.training.paths, invariant_.result.file));
    table("the same with the paper's Table I rheology (mu_w = mu_pw)",
          pipeline::validate_each(training_, shipped_.training.paths, paper_));
  }

  // Every steady scene with the local and with the nonlocal rheology (its own q6 map, the
  // continuum fit with A fitted to each training flow's latest steady bed): the fixed bed is where they
  // differ; then leave-one-scene-out over the scenes with a creeping bed.
  void validate_nonlocal(const fitting::RheologyFile& file) {
    // The local rows: the in-sample and held-out validations already made, the steady ones, in
    // the order of shipped_.steady (training first).
    for (std::size_t r = 0; r < training_.size(); ++r)
      if (training_[r]->steady_state == io::SteadyState::reached) local_rows_.push_back(in_sample_[r]), ++steady_training_;
    for (std::size_t r = 0; r < held_out_rows_.size(); ++r)
      if (held_out_[r]->steady_state == io::SteadyState::reached) local_rows_.push_back(held_out_rows_[r]);
    const pipeline::ProfilesSet nonlocal = pipeline::with_scene_change(
        shipped_.steady, shipped_.steady_paths, [](io::Scene& s) { s.continuum.rheology = io::RheologyModel::nonlocal; });
    const std::vector<const io::Profiles*> pointers = nonlocal.pointers();
    nonlocal_rows_ = pipeline::validate_each(pointers, shipped_.steady_paths, file);
    table("the nonlocal fluidity rheology ([continuum] rheology = \"nonlocal\", A fitted to each training flow's "
          "latest steady creeping bed): each steady shipped scene with its own q6 map and the continuum-measure fit",
          nonlocal_rows_);
    if (leave_one_out_dem_.empty()) return;
    for (std::size_t r = 0; r < pointers.size(); ++r)
      if (pipeline::creeping_bins(*pointers[r]).size() >= pipeline::kMinCreepingBins) creeping_rows_.push_back(r);
    pipeline::RheologyFitSettings with_amplitude = settings_;
    with_amplitude.fit_nonlocal_amplitude = true;
    nonlocal_loo_ = pipeline::leave_one_out(pointers, shipped_.steady_paths, fitting::FrictionMeasure::continuum,
                                            with_amplitude, {}, creeping_rows_);
    table("leave-one-scene-out with the nonlocal rheology: each steady shipped scene with a creeping bed predicted with "
          "the rheology and wall ratio fitted to the others, A to the other flows' latest steady beds, its own q6 map",
          nonlocal_loo_);
    // The later steady states with a creeping bed, each with its flow's fold (local and nonlocal).
    later_beds_ = pipeline::held_out_beds(shipped_.steady, shipped_.steady_paths, later_, shipped_.later.paths, settings_);
    std::vector<NamedValidation> later_rows;
    for (const pipeline::HeldOutBed& bed : later_beds_) later_rows.push_back(bed.nonlocal);
    if (!later_rows.empty())
      table("the later steady states with a creeping bed, each predicted with its flow's leave-one-scene-out fit "
            "(the nonlocal rheology; A from the other flows' latest beds)",
            later_rows);
  }

  // The sidewalls with the lateral stress wall law ([continuum] wall_law = "lateral_stress", K*(I)
  // fitted with the rest): the leave-one-scene-out with the DEM's q6 maps and from the scene alone,
  // beside the constant ratio's.
  void compare_wall_laws() {
    if (leave_one_out_dem_.empty()) return;
    const pipeline::ProfilesSet lateral = pipeline::with_scene_change(
        shipped_.steady, shipped_.steady_paths, [](io::Scene& s) { s.continuum.wall_law = io::WallLaw::lateral_stress; });
    const std::vector<const io::Profiles*> pointers = lateral.pointers();
    const auto with_dem_map = pipeline::leave_one_out(pointers, shipped_.steady_paths, fitting::FrictionMeasure::continuum,
                                                      settings_);
    table("leave-one-out with the lateral stress wall law: each steady shipped scene predicted with the rheology, K* "
          "and sliding fraction fitted to the others, its own q6 map",
          with_dem_map);
    const auto scene_alone = pipeline::leave_one_out(pointers, shipped_.steady_paths, fitting::FrictionMeasure::continuum,
                                                     settings_, {pipeline::OrderSource::closure, false});
    table("leave-one-scene-out from the scene alone with the lateral stress wall law", scene_alone);
    wall_laws_ = wall_law_table(leave_one_out_dem_, leave_one_out_closure_, with_dem_map, scene_alone, shipped_.steady,
                                flows_);
  }

  // 5. The paper's claims on the shipped DEM data; the model check on the invariant fit's own bins
  // and on the flowing bins of the steady held-out scenes (the same selection rules).
  void compare_with_paper() {
    const fitting::Rheology& rheology = invariant_.result.file.rheology;
    const fitting::ModelCheck in_sample = fitting::check_model(rheology, invariant_.selection.flowing, 0.1);
    const fitting::ModelCheck held_out =
        pipeline::model_check_of(held_out_, shipped_.held_out.paths, rheology, settings_.rules);
    claims_ = pipeline::paper_claims(flows_, invariant_.result.file, in_sample, held_out);
    report_.section("the reference paper's claims one by one, on the latest steady shipped DEM profile of each flow at N = 4500, "
                    "beta = 28 deg",
                    [&](std::FILE* f) { std::fputs(pipeline::paper_claims_table(claims_).c_str(), f); });
  }

  // 6. The paper's figures and the runs' flow histories.
  void draw_figures(const fs::path& out) const {
    std::vector<ProfileRun> series;
    for (std::size_t r = 0; r < training_.size(); ++r)
      series.push_back({run_label(*training_[r]), training_[r], prediction_of(in_sample_[r].run)});
    // Fig. 3 over every shipped steady scene, the held-out ones with their out-of-sample predictions.
    std::vector<ProfileRun> all_series = series;
    for (std::size_t r = 0; r < held_out_.size(); ++r)
      all_series.push_back({run_label(*held_out_[r]) + " (held out)", held_out_[r], prediction_of(held_out_rows_[r].run)});
    std::vector<std::string> figures = {centreline_profiles_figure(all_series, out.string())};
    // Figs. 5 and 6 in both measures: the paper's, and the one the predictions use.
    for (const pipeline::ProfilesFit* fit : {&invariant_, &continuum_}) {
      std::vector<RheologyPoint> points;
      for (const fitting::FitBin& b : fit->selection.flowing) points.push_back({b.I, b.mu, b.phi, b.q6});
      const fitting::RheologyFile& file = fit->result.file;
      figures.push_back(rheology_figure(points, file.rheology, file.measure, settings_.rules.disordered_q6_max,
                                        settings_.rules.ordered_q6_min, out.string()));
      figures.push_back(parity_figure(points, file.rheology, file.measure, settings_.rules.disordered_q6_max,
                                      settings_.rules.ordered_q6_min, out.string()));
    }
    // The q6 and vx cross-sections (the paper's Fig. 4 is μpw = 0.1's), training and held out.
    for (std::size_t r = 0; r < training_.size(); ++r)
      figures.push_back(cross_section_figure(series[r], out.string(),
                                             "cross_section_" + fs::path(shipped_.training.paths[r]).stem().string()));
    for (std::size_t r = 0; r < held_out_.size(); ++r)
      figures.push_back(cross_section_figure(all_series[training_.size() + r], out.string(),
                                             "cross_section_" + fs::path(shipped_.held_out.paths[r]).stem().string()));
    // The flow histories of the shipped runs that kept one: steady when, and averaged over what.
    std::vector<HistoryRun> histories;
    for (const auto* set : {&training_, &held_out_})
      for (const io::Profiles* p : *set)
        if (HistoryRun h = history_run(*p); !h.time.empty()) histories.push_back(std::move(h));
    if (!histories.empty()) figures.push_back(history_figure(histories, out.string()));
    std::printf("\nfigures (PNG, with their gnuplot scripts) in %s:\n", out.c_str());
    for (const auto& f : figures) std::printf("  %s\n", fs::path(f).filename().c_str());
  }

  // 5b. The steady states of order and flow of the disordered end case (the training scene with
  // the least wall friction, the steepest of those) across the inclinations where its bulk goes
  // from ordered to disordered, from its scene alone with the continuum fit's closure.
  void scan_order_steady_states() {
    const fitting::RheologyFile& file = continuum_.result.file;
    if (!file.order_closure || file.order_closure->form != fitting::OrderClosureForm::stress_ratio) return;
    const io::Profiles* end_case = nullptr;
    for (const io::Profiles* p : training_) {
      const auto& c = p->scene.channel;
      if (!end_case || c.wall_friction < end_case->scene.channel.wall_friction ||
          (c.wall_friction == end_case->scene.channel.wall_friction &&
           c.inclination_deg > end_case->scene.channel.inclination_deg))
        end_case = p;
    }
    std::vector<double> betas;
    for (int i = 0; i <= 20; ++i) betas.push_back(24.0 + 0.1 * i);
    steady_states_ = pipeline::steady_state_table(pipeline::scan_inclination(end_case->scene, file, betas));
    char title[256];
    std::snprintf(title, sizeof title,
                  "steady states of order and flow from the scene alone: N = %lld, Lx = %g, mu_pw = %g over beta, "
                  "from the bulk ordered and disordered throughout (continuum fit's closure)",
                  static_cast<long long>(end_case->scene.particles.count), end_case->scene.channel.length,
                  end_case->scene.channel.wall_friction);
    report_.section(title, [&](std::FILE* f) { std::fputs(steady_states_.c_str(), f); });
  }

  // 7. The generated documents: the report of every table, the README's summary block.
  void write_documents(const DemoOptions& options) const {
    if (!options.report_path.empty()) {
      const std::string md = report_.markdown(
          "Validation report", "Generated by `make demo` (`granflow demo --report`), granflow " +
                                   io::granflow_version() + ", from the shipped data in `data/`. Do not edit: rerun.");
      io::write_atomically(options.report_path, [&](const std::string& temporary) {
        std::ofstream file(temporary);
        file << md;
        if (!file) throw Error("demo: cannot write " + options.report_path);
      });
      std::printf("report: %s\n", options.report_path.c_str());
    }
    if (!options.readme_path.empty()) {
      replace_generated_block(options.readme_path, "validation summary",
                              summary_table(in_sample_, training_, held_out_rows_, held_out_, later_rows_, later_, flows_));
      replace_generated_block(options.readme_path, "nonlocal rheology",
                              nonlocal_table(local_rows_, nonlocal_rows_, shipped_.steady, steady_training_,
                                             leave_one_out_dem_, nonlocal_loo_, creeping_rows_, flows_) +
                                  later_nonlocal_table(later_beds_, flows_));
      if (!leave_one_out_closure_.empty())
        replace_generated_block(options.readme_path, "scene-alone prediction",
                                scene_alone_table(leave_one_out_dem_, leave_one_out_closure_, shipped_.steady, flows_));
      replace_generated_block(options.readme_path, "paper claims", pipeline::paper_claims_table(claims_));
      if (!wall_laws_.empty()) replace_generated_block(options.readme_path, "wall laws", wall_laws_);
      if (!steady_states_.empty())
        replace_generated_block(options.readme_path, "order steady states", steady_states_);
      std::printf("summary table: %s\n", options.readme_path.c_str());
    }
  }

 private:
  // Every steady shipped profile, the later states of the flows last (so that a flow's latest
  // state is the last of its profiles).
  static std::vector<const io::Profiles*> latest_last(const std::vector<const io::Profiles*>& steady,
                                                      const std::vector<const io::Profiles*>& later) {
    std::vector<const io::Profiles*> all = steady;
    for (const io::Profiles* p : later)
      if (p->steady_state == io::SteadyState::reached) all.push_back(p);
    return all;
  }
  // With the nonlocal amplitude for the fit the predictions use (the continuum measure).
  pipeline::ProfilesFit fit(fitting::FrictionMeasure measure, bool nonlocal_amplitude) const {
    pipeline::RheologyFitSettings settings = settings_;
    settings.fit_nonlocal_amplitude = nonlocal_amplitude;
    return pipeline::fit_steady_profiles(training_, shipped_.training.paths, measure, settings);
  }
  void table(const std::string& title, const std::vector<NamedValidation>& rows) {
    report_.section(title, [&](std::FILE* f) { print_validation_table(rows, f); });
  }

  const fitting::RheologyFile paper_;
  const pipeline::ShippedData shipped_;
  const std::vector<const io::Profiles*> training_, held_out_, later_;
  const std::vector<const io::Profiles*> flows_;  // every steady flow, each flow's latest state last
  const pipeline::RheologyFitSettings settings_;
  std::vector<NamedValidation> leave_one_out_dem_, leave_one_out_closure_, local_rows_, nonlocal_rows_, nonlocal_loo_;
  std::vector<std::size_t> creeping_rows_;  // of shipped_.steady, the scenes with a creeping bed
  std::vector<pipeline::HeldOutBed> later_beds_;  // the later states with a creeping bed, with their flow's fold
  std::size_t steady_training_ = 0;  // of local_rows_, the fit's own scenes
  pipeline::ProfilesFit invariant_, continuum_;
  std::vector<NamedValidation> in_sample_, held_out_rows_, later_rows_;
  std::vector<pipeline::PaperClaim> claims_;
  std::string steady_states_;  // the markdown table of scan_order_steady_states
  std::string wall_laws_;      // the markdown table of compare_wall_laws
  DemoReport report_;
};

void run_demo(const DemoOptions& options) {
  // The generated documents are checked before the work, like every output.
  if (!options.report_path.empty()) io::check_output_file(options.report_path);
  if (!options.readme_path.empty()) io::check_output_file(options.readme_path);
  fitting::quiet_solver_logging();
  Demo demo(data_folder());
  demo.describe_data();
  demo.fit_both_measures();
  demo.validate();
  demo.compare_with_paper();
  demo.scan_order_steady_states();
  demo.draw_figures(fs::absolute("granflow-demo"));
  demo.write_documents(options);
}

}  // namespace

void add_demo_command(CLI::App& app, const Invocation&) {
  auto options = std::make_shared<DemoOptions>();
  CLI::App* demo = app.add_subcommand("demo", "Run the whole pipeline on the shipped data");
  demo->add_option("--report", options->report_path, "Also write every table into this markdown report");
  demo->add_option("--readme", options->readme_path,
                   "Also write the in-sample / held-out summary table into this document's generated block");
  demo->callback([options] { run_demo(*options); });
}

}  // namespace granflow::cli
