#pragma once
// The data a rheology fit works on: one coarse-grained bin per entry, from a profiles file
// (/mean and /std of inertial_number, mu, phi, q6) or from a CSV file (I,mu,phi,q6[,mu_std,phi_std]).
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "granflow/fitting/friction_measure.hpp"

namespace granflow::fitting {

constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// An immutable text shared by its copies: a bin's origin and input, copied with the bin from
// selection to fit (a copy is a reference count, not an allocation) and read only for messages.
class SharedText {
 public:
  SharedText() = default;
  SharedText(std::string text) : text_(std::make_shared<const std::string>(std::move(text))) {}
  SharedText(const char* text) : SharedText(std::string(text)) {}
  const std::string& str() const { return text_ ? *text_ : empty(); }
  operator const std::string&() const { return str(); }
  friend bool operator==(const SharedText& a, const std::string& b) { return a.str() == b; }
  friend bool operator==(const SharedText& a, const char* b) { return a.str() == b; }
  friend std::ostream& operator<<(std::ostream& out, const SharedText& t) { return out << t.str(); }

 private:
  static const std::string& empty() {
    static const std::string none;
    return none;
  }
  std::shared_ptr<const std::string> text_;
};

struct FitBin {
  double I = 0.0;    // inertial number I = γ̇ d / √(P/ρp)
  double mu = 0.0;   // μ = |τ|/P
  double phi = 0.0;  // volume fraction
  double q6 = 0.0;   // phase-coherent bond-orientational order in the x–z plane
  // Standard deviations over the sets of μ and φ; empty when the input has none (CSV without the
  // columns). A NaN std (a profiles bin too empty to measure it) makes the bin undefined.
  std::optional<double> mu_std, phi_std;
  // Position of the bin centre: height above the base y = 0, depth below the free surface y = H and
  // distance to the nearer sidewall; kNotMeasured for inputs without positions (CSV), which the
  // base, surface and wall rules skip.
  double height = kNotMeasured;
  double depth = kNotMeasured;
  double wall_distance = kNotMeasured;  // from the bin centre to the nearer sidewall, W/2 − |z|
  // Where the bin came from, for messages (where()): a CSV row keeps its line in the source, a
  // profiles bin its spelled-out place "file.h5 bin [iy][iz] (y, z)".
  SharedText origin;
  SharedText source;  // the input file (one text for all its bins); variances are pooled over bins of one input only
  long line = 0;      // CSV: the row's line (0: not a CSV row)

  // "file.csv:12", or the origin
  std::string where() const { return line > 0 ? source.str() + ":" + std::to_string(line) : origin.str(); }

  bool has_position() const { return !std::isnan(height) && !std::isnan(depth); }
};

using FitData = std::vector<FitBin>;

// Reads one input: a CSV file (name ending in .csv, any case) or a profiles HDF5 file. The
// friction measure (friction_measure.hpp) applies to profiles; a CSV's columns are taken as given.
FitData read_fit_data(const std::string& path, FrictionMeasure measure = FrictionMeasure::invariant);
bool is_csv_path(const std::string& path);  // ends in .csv, any case

}  // namespace granflow::fitting
