#pragma once
// Fit data from CSV, for coarse-grained data from other DEM codes (docs/formats.md "CSV for fit"):
// a header naming the columns I, mu, phi, q6 (required, any order) and mu_std, phi_std (optional),
// then one bin per row. Blank lines and lines starting with '#' are skipped. Every value must be
// a finite, non-negative number; a bad row is an Error naming file:line and the column.
#include <string>

#include "granflow/fitting/fit_data.hpp"

namespace granflow::fitting {

FitData read_csv_data(const std::string& path);
FitData parse_csv_data(const std::string& text, const std::string& source);

}  // namespace granflow::fitting
