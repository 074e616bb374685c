#pragma once
// The library entry point of the continuum model: a scene, a rheology and a q6 map in, the
// predicted cross-section field out (docs/formats.md "Field (HDF5)"), with its outcome stated.
//
// What is solved is only what the scene needs: a z-independent scene (frictionless walls, or
// Coulomb walls with μw = 0, and q6 constant across the width) is solved in 1D; a mirror-symmetric
// one (q6 symmetric in z, even nz) on half the width; the field is always the full ny × nz grid.
//
// Outcomes:
//   flowing                 the steady state, its regularisation error recorded;
//   static_bed              gravity cannot overcome μs and the walls: u = 0 everywhere, said so;
//   local_model_breakdown   somewhere the stress ratio the flow demands reaches the end of the
//                           dense local law (I beyond I_floor, where φ(I) = φ_floor, close to
//                           μm(q6)): reported with where and how large. The field then holds the
//                           well-posed extension of local_rheology.hpp (μ continued linearly,
//                           φ = φ_floor there), which is an answer only if the caller opted in
//                           ([continuum] breakdown = "extend"); `granflow predict` refuses it otherwise.
// No steady state (tan β ≥ μm(q6) at the free surface, where walls carry no load since P → 0, or
// no solver reaching one) is a granflow::Error(no_solution) with one line.
//
// Under [continuum] wall_law = "lateral_stress" the sidewalls' μw of each row is the scene's μw
// (μpw f, fitting::continuum_scene) times the bulk's lateral stress ratio K*(I, q6) of that row
// (fitting/lateral_stress_ratio.hpp), lagged with the mass balance until it settles; the
// rheology must carry K*, else an Error(bad_input).
//
// An order closure of the stress_ratio form (fitting/order_closure.hpp) orders on the flow's own
// stress ratio: the flow and the order field are then solved in turn until the field is still
// (at most 30 passes, else an Error(no_solution) saying by how much it still moved).
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "granflow/continuum/q6_map.hpp"
#include "granflow/continuum/solver_stats.hpp"
#include "granflow/fitting/rheology.hpp"
#include "granflow/io/field_file.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::continuum {

enum class Outcome { flowing, static_bed, local_model_breakdown };
const char* outcome_name(Outcome outcome);

// The problem actually solved: one column, half the width (mirror symmetry), or the full width.
enum class Reduction { one_d, half_width, full_width };
const char* name_of(Reduction reduction);  // "1d", "half_width", "full_width" (the field file's note)

struct PredictionOptions {
  bool reduce = true;  // solve in 1D or on half the width when the scene allows
  std::function<void(const std::string&)> progress;
  // The stress_ratio closure's coupled solve: its first order field from this stress ratio instead
  // of [continuum] order_start — a solved field's (stress_ratio_of), so that a scene with moved
  // parameters starts on the steady state it was moved from (the prediction band).
  std::optional<StressRatioMap> initial_stress_ratio;
};

// A solved field's cell stress ratios /field/mu as the closure's stress ratio map, tan β where a
// cell carries no stress (P = 0).
StressRatioMap stress_ratio_of(const io::Field& field, double tan_beta);

struct BreakdownReport {
  int faces = 0;                 // faces past I_floor
  double y = 0.0, z = 0.0;       // where the worst is
  double stress_ratio = 0.0;     // |τ|/P the flow demands there
  double mu_m = 0.0;             // μm(q6) there
  double inertial_number = 0.0;  // I there
  double I_floor = 0.0;          // end of the dense law there
  std::string text;              // one line
};

struct Prediction {
  io::Field field;
  Outcome outcome = Outcome::flowing;
  BreakdownReport breakdown;
  Reduction reduction = Reduction::full_width;
  double height = 0.0;
  double flow_rate = 0.0;              // ∫∫ φ u dy dz over the full section (solid volume flux / Lx⁰)
  double surface_centre_velocity = 0.0;
  double fixed_bed_height = 0.0;       // at the centre line
  double max_wall_slip = 0.0;
  double regularisation = 0.0;         // final ε
  double regularisation_flow_rate_change = 0.0;  // relative, last two continuation levels
  std::string regularisation_limited_by;         // "" unless the solver could not go lower
  double gravity_force = 0.0, base_force = 0.0, wall_force = 0.0;  // per unit length downslope
  int nonlocal_iterations = 0;         // fixed-point iterations of the nonlocal rheology (0: local)
  double nonlocal_amplitude = 0.0;     // the A it used (0: local), A_d with an ordered one
  double nonlocal_amplitude_ordered = NAN;  // A_o (NaN: A uniform)
  int order_passes = 0;                // flow solves of the order closure's stress_ratio form (0: q6 given)
  SolverStats stats;
  double run_time_seconds = 0.0;
};

Prediction predict(const io::Scene& scene, const fitting::Rheology& rheology, const Q6Source& q6,
                   const PredictionOptions& options = {});

// The walls' effective friction of a prediction, Σ τw / Σ P over the rows where the walls slide
// (slip above 100 regularisation widths, where s_δ(u) is 1 to 5e-5), both walls: the constant
// law's μw, and what the lateral stress law's rows come to (NaN where no row slides).
double sliding_wall_friction(const Prediction& prediction);

// The nonlocal predictions of one scene at many amplitudes A (the amplitude fit): the local steady
// state every one of them relaxes from is solved once, on construction; at(A, A_o) is then what
// predict() returns for the scene with the nonlocal rheology, A and (if given) the ordered A_o.
class NonlocalPredictions {
 public:
  NonlocalPredictions(const io::Scene& scene, const fitting::Rheology& rheology, const Q6Source& q6);
  Prediction at(double amplitude, std::optional<double> ordered_amplitude = std::nullopt) const;

 private:
  struct Inputs;
  std::shared_ptr<Inputs> inputs_;
};

}  // namespace granflow::continuum
