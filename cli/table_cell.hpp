#pragma once
// One cell of a printed table: the number in its printf format, or "-" where it is undefined (NaN,
// infinite).
#include <cmath>
#include <cstdio>
#include <string>

namespace granflow::cli {

inline std::string table_cell(double value, const char* format) {
  if (!std::isfinite(value)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace granflow::cli
