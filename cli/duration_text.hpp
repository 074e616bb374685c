#pragma once
// A wall-clock duration as a person reads it: "42s", "3m07s", "2h05m"; "?" when unknown.
#include <cmath>
#include <cstdio>
#include <string>

namespace granflow::cli {

inline std::string duration_text(double seconds) {
  if (!(seconds >= 0.0) || std::isinf(seconds)) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

}  // namespace granflow::cli
