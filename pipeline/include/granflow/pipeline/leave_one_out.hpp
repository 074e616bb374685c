#pragma once
// Leave-one-scene-out: each profile predicted with the rheology (and wall ratio) fitted to all the
// others — how well one global fit carries to a scene it has not seen. The out-of-sample measure
// of a fit: a threshold on it is a threshold on prediction, not on the fit.
#include <string>
#include <vector>

#include "granflow/pipeline/rheology_from_data.hpp"
#include "granflow/pipeline/validation_run.hpp"

namespace granflow::pipeline {

// One row per profile, named by its file stem; sources[i] names profiles[i].
std::vector<NamedValidation> leave_one_out(const std::vector<const io::Profiles*>& profiles,
                                           const std::vector<std::string>& sources,
                                           fitting::FrictionMeasure measure, const RheologyFitSettings& settings);

}  // namespace granflow::pipeline
