#include "granflow/fitting/fit_data.hpp"

#include <algorithm>
#include <cctype>

#include "granflow/fitting/csv_data.hpp"
#include "granflow/fitting/profile_data.hpp"

namespace granflow::fitting {

FitData read_fit_data(const std::string& path, FrictionMeasure measure) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower.size() >= 4 && lower.compare(lower.size() - 4, 4, ".csv") == 0) return read_csv_data(path);
  return read_profile_data(path, measure);
}

}  // namespace granflow::fitting
