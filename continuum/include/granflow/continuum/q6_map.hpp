#pragma once
// The order parameter q6 on the continuum grid: a uniform value, the q6 map of a profiles file
// (its bin centres) interpolated bilinearly to the cell centres, held constant beyond the outermost
// bin centres, or the order-field closure of a rheology file solved on the grid itself
// (order_field.hpp), which follows the height as the prediction iterates it and, in its
// stress_ratio form, the flow's stress ratio (prediction.hpp solves the two together).
#include <limits>
#include <string>

#include "granflow/continuum/cross_section_grid.hpp"
#include "granflow/fitting/order_closure.hpp"
#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::continuum {

enum class Q6Kind { uniform, tabulated, closure };

// The flow's stress ratio μ_c that the closure's stress_ratio form orders on: uniform (the guess
// before a flow is solved) or tabulated at the centres of a solved field's cells, interpolated
// like a q6 map.
struct StressRatioMap {
  double uniform = std::numeric_limits<double>::quiet_NaN();  // NaN: not known (no flow solved)
  Eigen::VectorXd y, z;   // tabulated: cell centres (increasing); empty: uniform
  io::SectionMap values;  // tabulated: [ny][nz]
};

// q6 as a function of the cross-section.
struct Q6Source {
  Q6Kind kind = Q6Kind::uniform;
  double uniform = 0.0;                // uniform
  Eigen::VectorXd y, z;                // tabulated: bin centres (increasing)
  io::SectionMap values;               // tabulated: [ny][nz]
  fitting::OrderClosure closure;       // closure
  double wall_friction = 0.0;          // closure: the scene's particle–wall μpw
  StressRatioMap stress_ratio;         // closure, stress_ratio form: the flow's μ_c
  std::string source;  // for messages and notes: "uniform 0.08", the profiles file, "closure (file)"
};

Q6Source uniform_q6(double q6);
// The /mean/q6 map of profiles; bins without a value (empty, above the surface) take the
// nearest measured value of their column. Throws naming the file if it has no q6 map.
Q6Source q6_from_profile_map(const io::Profiles& profiles);
Q6Source q6_from_profiles(const std::string& path);
Q6Source q6_from_map(Eigen::VectorXd y, Eigen::VectorXd z, io::SectionMap values, std::string source);
// The closure at the particle–wall friction mu_pw; `rheology_source` names the file it came from.
Q6Source q6_from_closure(const fitting::OrderClosure& closure, double mu_pw, const std::string& rheology_source);

// The closure's stress_ratio form: the order field follows the flow's stress ratio, so order and
// flow are solved together (prediction.hpp).
bool orders_on_the_flow(const Q6Source& q6);

// q6 at every cell centre of the grid, [ny][nz].
io::SectionMap q6_on_grid(const Q6Source& q6, const CrossSectionGrid& grid);

}  // namespace granflow::continuum
