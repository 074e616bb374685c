#pragma once
// From training data (DEM profiles or CSV rows) to a rheology file, with one rule set for every
// front end (`granflow fit`, the demo, leave-one-out):
//   1. gather the bins of every input in one friction measure (fitting/friction_measure.hpp) and,
//      in the continuum measure, the sliding wall bins of the same profiles;
//   2. select the disordered and ordered flowing bins (fitting/bin_selection.hpp);
//   3. fit each state that has at least `min_bins` bins with Ceres (fitting/rheology_fit.hpp),
//      the parameters in `fit.shared` jointly when both states are fitted;
//   4. a state with fewer bins takes the fallback file's parameters (no standard errors, n_points
//      0); without a fallback it is fitted anyway, and the fit refuses it with its own message;
//   5. the ordered state's q̄6 must exceed the disordered one's (the interpolation in q6 needs it);
//   6. in the continuum measure, the walls' effective friction ratio from the wall bins; and the
//      wall law that follows the flow: the bulk's lateral stress ratio K*(I, q6) fitted to the
//      bulk bins at the states' q̄6 (fitting/lateral_stress_ratio.hpp) with the wall bins' sliding
//      fraction, in the file's "wall_lateral_stress" section (left out, and the reason kept in
//      RheologyFitResult::lateral_stress_note, where the bins cannot determine it);
//   7. with steady profiles at two or more wall frictions, the order-field closure fitted to their
//      q6 maps (order_closure_fit.hpp), written into the file's "order_closure" section;
//   8. when asked, and a steady profile has a creeping bed, the nonlocal amplitude A fitted to the
//      creep (nonlocal_amplitude_fit.hpp), written into the file's "nonlocal" section; the beds are
//      the latest steady state of each flow among the fitted profiles and the settings' creep
//      profiles (a bed still compacting creeps faster than its steady state).
// Step 2 is separate so that a front end can report the selection before the fit can fail.
#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "granflow/fitting/bin_selection.hpp"
#include "granflow/fitting/fit_data.hpp"
#include "granflow/fitting/friction_measure.hpp"
#include "granflow/fitting/lateral_stress_ratio.hpp"
#include "granflow/fitting/rheology_file.hpp"
#include "granflow/fitting/rheology_fit.hpp"
#include "granflow/fitting/wall_friction.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/pipeline/nonlocal_amplitude_fit.hpp"
#include "granflow/pipeline/order_closure_fit.hpp"

namespace granflow::pipeline {

// Step 1: the bins to fit and, in the continuum measure, the wall bins beside them; the steady
// profiles for the order closure and the nonlocal amplitude: a transient's q6 map is not a steady
// order field, and of several profiles of one flow only the latest is (the bins of all of them
// are fitted: each is a state of the flow).
struct TrainingData {
  fitting::FrictionMeasure measure = fitting::FrictionMeasure::invariant;
  fitting::FitData bins;
  fitting::WallBins wall;
  fitting::LateralStressBins lateral_stress;
  std::vector<io::Profiles> steady_profiles;
  std::vector<std::string> steady_sources;
};

// Every input file, CSV or profiles HDF5 (wall bins from the profiles only).
TrainingData read_training_data(const std::vector<std::string>& paths, fitting::FrictionMeasure measure);
// Profiles already read; `source` names each in messages.
void add_profiles(TrainingData& data, const io::Profiles& profiles, const std::string& source);

struct RheologyFitSettings {
  fitting::SelectionRules rules;
  fitting::FitOptions fit;
  std::size_t min_bins = 4;                       // a state is fitted from at least this many bins
  std::optional<fitting::RheologyFile> fallback;  // else the parameters of this file
  bool fit_nonlocal_amplitude = false;            // step 8 (one nonlocal solve per scene and evaluation)
  // step 6: the lateral stress ratio's form (one line in I: what the shipped scenes prefer out of sample)
  fitting::LateralStressForm lateral_stress_form = fitting::LateralStressForm::linear_I;
  NonlocalFitForm nonlocal_form;                  // the fluidity equation step 8 fits A with
  // more creeping beds for step 8 (steady profiles, named by creep_sources), under the fitted laws:
  // later states of the fitted flows, or other scenes; of one flow only the latest state's bed
  std::vector<const io::Profiles*> creep_profiles;
  std::vector<std::string> creep_sources;
  fitting::OrderClosureForm order_closure_form = fitting::OrderClosureForm::stress_ratio;  // step 7
  std::function<void(const std::string&)> progress;  // hears step 8's evaluations (may be empty)
};

enum class StateSource { fitted, fallback };
enum State : std::size_t { disordered = 0, ordered = 1 };

struct RheologyFitResult {
  std::array<fitting::StateFit, 2> states;  // [disordered, ordered]
  std::array<StateSource, 2> sources{StateSource::fitted, StateSource::fitted};
  fitting::RheologyFile file;
  std::optional<OrderClosureFit> order_closure;  // step 7, when the data allow it
  std::optional<NonlocalAmplitudeFit> nonlocal_amplitude;  // step 8, when asked and the data allow it
  std::string lateral_stress_note;  // step 6: why the file has no wall_lateral_stress ("" when it has one)
};

// Step 8's beds, as the steady profiles of a TrainingData: each flow's latest steady state among
// data's steady profiles and the settings' creep profiles (a file among both counted once).
TrainingData creeping_bed_profiles(const TrainingData& data, const RheologyFitSettings& settings);

// Steps 3–8 on the selection of step 2.
RheologyFitResult fit_rheology_file(const fitting::BinSelection& selection, const TrainingData& data,
                                    const RheologyFitSettings& settings);

// Steps 1–8 over profiles already read, the steady ones only (a transient is not rheology),
// keeping the selection for the figures and tables that show it.
struct ProfilesFit {
  fitting::BinSelection selection;
  RheologyFitResult result;
};
ProfilesFit fit_steady_profiles(const std::vector<const io::Profiles*>& profiles,
                                const std::vector<std::string>& sources, fitting::FrictionMeasure measure,
                                const RheologyFitSettings& settings);

}  // namespace granflow::pipeline
