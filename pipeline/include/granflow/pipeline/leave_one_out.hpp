#pragma once
// Leave-one-scene-out: each profile predicted with the rheology (wall ratio, order closure)
// fitted to all the others — how well one global fit carries to a scene it has not seen. The
// out-of-sample measure of a fit: a threshold on it is a threshold on prediction, not on the fit.
// With ValidationOptions::order = closure the left-out scene is predicted from its scene file alone: its q6 map
// from the closure fitted to the others' maps, its own map used only to score the prediction.
#include <string>
#include <vector>

#include "granflow/pipeline/rheology_from_data.hpp"
#include "granflow/pipeline/validation_run.hpp"

namespace granflow::pipeline {

// The profiles a left-out profile's fit may use: every one not of its flow (io::same_flow:
// another measurement of the same run), as indices in order, so that no state of the left-out
// scene is in its fit.
std::vector<std::size_t> fit_without(const std::vector<const io::Profiles*>& profiles, std::size_t left_out);
std::vector<std::size_t> fit_without(const std::vector<const io::Profiles*>& profiles, const io::Scene& flow);

// The settings of the fold that holds out `flow`: its creep profiles are the other flows' only (a
// later state of the held-out flow would calibrate A on the held-out scene itself).
RheologyFitSettings fold_settings(const RheologyFitSettings& settings, const io::Scene& flow);

// One row per profile, named by its file stem; sources[i] names profiles[i]. With left_out given,
// rows only for those profiles (indices into profiles). Each is fitted to fit_without's profiles
// with fold_settings.

std::vector<NamedValidation> leave_one_out(const std::vector<const io::Profiles*>& profiles,
                                           const std::vector<std::string>& sources,
                                           fitting::FrictionMeasure measure, const RheologyFitSettings& settings,
                                           const ValidationOptions& options = {},
                                           const std::vector<std::size_t>& left_out = {});

// One profile that need not be among `profiles` (a later state of one of their flows) predicted
// with the fit to every profile not of its flow, the same fold as leave_one_out's for that flow;
// named by source's file stem.
NamedValidation leave_flow_out(const std::vector<const io::Profiles*>& profiles, const std::vector<std::string>& sources,
                               const io::Profiles& target, const std::string& source, fitting::FrictionMeasure measure,
                               const RheologyFitSettings& settings, const ValidationOptions& options = {});

// The steady profiles of `targets` with a creeping bed (later states of the flows of `profiles`),
// each held out with its flow's fold (leave_flow_out) in the continuum measure: with the local
// rheology, and with the nonlocal one, A then fitted to the other flows' latest beds.
struct HeldOutBed {
  const io::Profiles* target = nullptr;
  NamedValidation local, nonlocal;
};
std::vector<HeldOutBed> held_out_beds(const std::vector<const io::Profiles*>& profiles,
                                      const std::vector<std::string>& sources,
                                      const std::vector<const io::Profiles*>& targets,
                                      const std::vector<std::string>& target_sources, const RheologyFitSettings& settings);

}  // namespace granflow::pipeline
