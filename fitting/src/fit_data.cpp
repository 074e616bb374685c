#include "granflow/fitting/fit_data.hpp"

#include <algorithm>
#include <cctype>

#include "granflow/fitting/csv_data.hpp"
#include "granflow/fitting/profile_data.hpp"

namespace granflow::fitting {

bool is_csv_path(const std::string& path) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.size() >= 4 && lower.compare(lower.size() - 4, 4, ".csv") == 0;
}

FitData read_fit_data(const std::string& path, FrictionMeasure measure) {
  return is_csv_path(path) ? read_csv_data(path) : read_profile_data(path, measure);
}

}  // namespace granflow::fitting
