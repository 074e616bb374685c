#include "granflow/io/profile_ranges.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "granflow/io/error.hpp"

namespace granflow::io {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The range a value must lie in; nan_allowed: NaN (not measured) passes; slack: how far outside
// a bound round-off may put a value computed in floating point.
struct Range {
  double low, high;
  bool nan_allowed;
  double slack = 0.0;
};
// A fraction or an order parameter bounded by 1 (q6, q6_3d: a lone bond gives exactly 1, which the
// sum can put a few ulps above; 1e-12 takes that and nothing a wrong value would be).
constexpr Range kFraction{0.0, 1.0, true, 1e-12};
constexpr Range kNonNegative{0.0, kInfinity, true};
constexpr Range kFinite{-kInfinity, kInfinity, true};

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);  // enough digits to show a value just outside its bound
  return text;
}

std::string range_text(const Range& r) {
  if (r.high == kInfinity) return r.low == -kInfinity ? "finite" : "at least " + number(r.low);
  return "[" + number(r.low) + ", " + number(r.high) + "]";
}

// Where a bin is, for the message: "/mean/phi[3][5] (y = 3.5, z = -1.5)".
std::string bin_text(const std::string& dataset, Eigen::Index i, Eigen::Index k, double y, double z) {
  return dataset + "[" + std::to_string(i) + "][" + std::to_string(k) + "] (y = " + number(y) + ", z = " + number(z) +
         ")";
}

struct Checker {
  const Profiles& p;
  const std::string& path;

  bool inside_material(Eigen::Index i, Eigen::Index k) const {
    const auto it = p.mean.find("phi");
    return it != p.mean.end() && it->second(i, k) >= kMaterialVolumeFraction;
  }

  void fail(const std::string& where, double value, const std::string& why) const {
    throw Error(path + ": " + where + " is " + number(value) + ", " + why);
  }

  // Every value of a map (rows at ys, columns at zs) in range; only_inside: in material bins only.
  void map(const std::string& dataset, const SectionMap& m, const Range& r, const Eigen::VectorXd& ys,
           const Eigen::VectorXd& zs, bool only_inside = false) const {
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index k = 0; k < m.cols(); ++k) {
        const double v = m(i, k);
        const bool checked = !only_inside || inside_material(i, k);
        if (std::isnan(v)) {
          if (checked && !r.nan_allowed)
            fail(bin_text(dataset, i, k, ys[i], zs[k]), v,
                 only_inside ? "not measured inside the material (phi >= " + number(kMaterialVolumeFraction) + ")"
                             : "not measured; every bin must have it");
          continue;
        }
        if (std::isinf(v)) fail(bin_text(dataset, i, k, ys[i], zs[k]), v, "not a finite value");
        if (checked && !(v >= r.low - r.slack && v <= r.high + r.slack))
          fail(bin_text(dataset, i, k, ys[i], zs[k]), v,
               "outside " + range_text(r) + (only_inside ? " inside the material" : ""));
      }
  }

  void grid(const std::string& dataset, const Eigen::VectorXd& g) const {
    for (Eigen::Index i = 0; i < g.size(); ++i) {
      if (!std::isfinite(g[i])) fail(dataset + "[" + std::to_string(i) + "]", g[i], "not a finite bin centre");
      if (i > 0 && !(g[i] > g[i - 1]))
        fail(dataset + "[" + std::to_string(i) + "]", g[i], "not above the previous bin centre " + number(g[i - 1]));
    }
  }
};

// The range of a /mean field: the bounded and non-negative ones by name, any other only finite.
Range mean_range(const std::string& name) {
  if (name == "phi") return {0.0, 1.0, false};
  for (const char* fraction : {"q6", "q6_local", "q6_noise_floor", "q6_local_noise_floor", "q6_excluded_fraction",
                               "q6_psi2", "q6_3d"})
    if (name == fraction) return kFraction;
  if (name == "number_density" || name == "u_rms" || name == "q6_in_layer_neighbours") return kNonNegative;
  return kFinite;
}

}  // namespace

void check_profile_ranges(const Profiles& p, const std::string& path) {
  const Checker check{p, path};
  check.grid("/grid/y", p.y);
  check.grid("/grid/z", p.z);
  for (const auto& [name, m] : p.mean) {
    check.map("/mean/" + name, m, mean_range(name), p.y, p.z);
    if (name == "vx") check.map("/mean/vx", m, {-kInfinity, kInfinity, false}, p.y, p.z, true);
    if (name == "pressure" || name == "mu" || name == "inertial_number")
      check.map("/mean/" + name, m, kNonNegative, p.y, p.z, true);
  }
  for (const auto& [name, m] : p.std) check.map("/std/" + name, m, kNonNegative, p.y, p.z);
  const Eigen::VectorXd walls = Eigen::Vector2d(-0.5 * p.scene.channel.width, 0.5 * p.scene.channel.width);
  for (const auto& [name, m] : p.wall_mean) check.map("/wall/mean/" + name, m, kFinite, p.y, walls);
  for (const auto& [name, m] : p.wall_std) check.map("/wall/std/" + name, m, kNonNegative, p.y, walls);
  if (p.fine_number_density.size() > 0)
    check.map("/fine/number_density", p.fine_number_density, kNonNegative, p.fine_y, p.z);
}

}  // namespace granflow::io
