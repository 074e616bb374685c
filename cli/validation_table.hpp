#pragma once
// The printed forms of validations (pipeline/validation_run.hpp): the table `validate` and the
// demo print, and the JSON object of `validate --json`.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "granflow/pipeline/validation_run.hpp"

namespace granflow::cli {

nlohmann::json validation_json(const pipeline::ValidationRun& run);
void print_validation_table(const std::vector<pipeline::NamedValidation>& rows, std::FILE* out = stdout);

}  // namespace granflow::cli
