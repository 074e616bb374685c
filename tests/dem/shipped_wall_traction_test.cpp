// The sidewall tractions measured from the wall contacts (/wall, dem/coarse_grain.hpp) against the
// bulk stress beside them, on every shipped profiles file that has both. The steady z-momentum
// balance ∂σzy/∂y + ∂σzz/∂z = 0 with σzy ≈ 0 in a flow along x leaves σzz uniform across the
// wall column, so the wall's normal traction (contacts on the wall plane) must equal the wall
// column's σzz (contact + streaming stress of the particles, coarse-grained over the column) —
// two measurements from different sums of the same run.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "granflow/io/profiles_file.hpp"

namespace {

namespace fs = std::filesystem;

// Σ|σw| / Σ|σzz(wall column)| over the bins inside the material (φ ≥ 0.3) on both walls: the
// force-weighted ratio (the near-surface bins, where both are small, count little).
struct WallToColumn {
  double ratio = NAN;
  std::size_t bins = 0;
};
WallToColumn wall_to_column(const granflow::io::Profiles& p) {
  const auto& phi = p.mean.at("phi");
  const auto& szz = p.mean.at("stress_zz");
  const auto& normal = p.wall_mean.at("normal_stress");
  double wall = 0.0, column = 0.0;
  WallToColumn r;
  const Eigen::Index nz = phi.cols();
  for (auto [side, col] : {std::pair<Eigen::Index, Eigen::Index>{0, 0}, {1, nz - 1}})
    for (Eigen::Index i = 0; i < phi.rows(); ++i)
      if (phi(i, col) >= 0.3) wall += std::abs(normal(i, side)), column += std::abs(szz(i, col)), ++r.bins;
  r.ratio = wall / column;
  return r;
}

// They agree to 1 %: bin by bin the two scatter by 1.5–3.4 % (sd of the ratio) over ≈ 85 bins, a
// standard error of the mean of 0.2–0.4 %, so 1 % is 3–5 of it — no bias between the wall
// contacts and the bulk stress at the wall. The two files made since the walls were measured
// (μpw = 0.05 and β = 26°, μpw = 1e-4) have /wall.
TEST(ShippedWallTraction, TheWallsNormalTractionIsTheWallColumnsSigmaZz) {
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(std::string(GRANFLOW_SOURCE_DATA) + "/profiles")) {
    if (e.path().extension() != ".h5") continue;
    const granflow::io::Profiles p = granflow::io::read_profiles(e.path().string());
    if (!p.wall_mean.count("normal_stress") || !p.mean.count("stress_zz")) continue;
    ++files;
    const WallToColumn r = wall_to_column(p);
    ASSERT_GE(r.bins, 40u) << e.path();
    EXPECT_NEAR(r.ratio, 1.0, 0.01) << e.path() << ": " << r.bins << " bins";
  }
  EXPECT_GE(files, 2u);
}

}  // namespace
