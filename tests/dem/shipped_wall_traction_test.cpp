// The sidewall tractions measured from the wall contacts (/wall, dem/coarse_grain.hpp) against the
// bulk stress beside them, on every shipped profiles file that has both. The steady z-momentum
// balance ∂σzy/∂y + ∂σzz/∂z = 0 with σzy ≈ 0 in a flow along x leaves σzz uniform across the
// wall column, so the wall's normal traction (contacts on the wall plane) must equal the wall
// column's σzz (contact + streaming stress of the particles, coarse-grained over the column) —
// two measurements from different sums of the same run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "granflow/io/profiles_file.hpp"

namespace {

namespace fs = std::filesystem;

// The ratio |σw| / |σzz(wall column)| of each bin inside the material (φ ≥ 0.3) on both walls.
std::vector<double> wall_to_column_ratios(const granflow::io::Profiles& p) {
  const auto& phi = p.mean.at("phi");
  const auto& szz = p.mean.at("stress_zz");
  const auto& normal = p.wall_mean.at("normal_stress");
  std::vector<double> ratios;
  const Eigen::Index nz = phi.cols();
  for (auto [side, column] : {std::pair<Eigen::Index, Eigen::Index>{0, 0}, {1, nz - 1}})
    for (Eigen::Index i = 0; i < phi.rows(); ++i)
      if (phi(i, column) >= 0.3) ratios.push_back(std::abs(normal(i, side)) / std::abs(szz(i, column)));
  return ratios;
}

// Averaged over a file's bins the two agree to within 4 standard errors of that mean (the bins'
// own scatter over √n; at 2–3 % per bin and about 85 bins, ≈ 1 %): no bias between the wall
// contacts and the bulk stress at the wall. The two files made since the walls were measured
// (μpw = 0.05 and β = 26°, μpw = 1e-4) have /wall.
TEST(ShippedWallTraction, TheWallsNormalTractionIsTheWallColumnsSigmaZz) {
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(std::string(GRANFLOW_SOURCE_DATA) + "/profiles")) {
    if (e.path().extension() != ".h5") continue;
    const granflow::io::Profiles p = granflow::io::read_profiles(e.path().string());
    if (!p.wall_mean.count("normal_stress") || !p.mean.count("stress_zz")) continue;
    ++files;
    const std::vector<double> r = wall_to_column_ratios(p);
    ASSERT_GE(r.size(), 40u) << e.path();
    double sum = 0.0, sum2 = 0.0;
    for (double x : r) sum += x, sum2 += x * x;
    const double n = double(r.size()), mean = sum / n;
    const double standard_error = std::sqrt((sum2 - n * mean * mean) / (n - 1.0) / n);
    EXPECT_NEAR(mean, 1.0, 4.0 * standard_error) << e.path() << ": " << r.size() << " bins";
  }
  EXPECT_GE(files, 2u);
}

}  // namespace
