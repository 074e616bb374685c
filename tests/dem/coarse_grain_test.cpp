#include "granflow/dem/coarse_grain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "../io/test_files.hpp"
#include "lattices.hpp"

namespace granflow::dem {
namespace {

using testing::add_particle;
constexpr double kPi = 3.14159265358979323846;

CoarseGrainOptions options_for(std::set<std::string> fields) {
  CoarseGrainOptions o;
  o.fields = std::move(fields);
  return o;
}

// A simple cubic lattice of spacing a filling x in [0, L), y in [0, ny a), z in [−W/2, W/2),
// shifted by (sx, sy, sz) so spheres straddle bin lines.
MeasurementFrame simple_cubic(double a, double L, int layers, double W, Vec3 shift, Vec3 velocity = {}) {
  MeasurementFrame f;
  f.length = L;
  f.width = W;
  for (int i = 0; i < int(L / a); ++i)
    for (int j = 0; j < layers; ++j)
      for (int k = 0; k < int(W / a); ++k)
        add_particle(f, {i * a + shift.x, j * a + shift.y, -0.5 * W + k * a + shift.z}, 1.0, velocity);
  return f;
}

// Saves an accumulator as it is (NAME_now.h5) and as an older version wrote it, without the
// sums named in `absent` (NAME_old.h5): the checkpoints a resume must still read.
void save_now_and_without(const CrossSectionAccumulator& sums, const granflow::testing::ScratchFolder& dir,
                          const std::string& name, const std::set<std::string>& absent) {
  {
    io::Hdf5Writer out(dir.file(name + "_now.h5"), "test", 1);
    sums.save(out, "/set");
    out.close();
  }
  io::Hdf5Reader now(dir.file(name + "_now.h5"), "test", 1);
  io::Hdf5Writer old(dir.file(name + "_old.h5"), "test", 1);
  old.attribute("/set", "samples", now.read_integer("/set", "samples"));
  for (const std::string& sum : now.members("/set"))
    if (!absent.count(sum)) old.write("/set/" + sum, now.read_doubles("/set/" + sum), 1);
  old.close();
}

TEST(CoarseGrain, SimpleCubicVolumeFractionIsPiOverSix) {
  MeasurementFrame f = simple_cubic(1.0, 6.0, 8, 6.0, {0.1, 0.37, 0.29});
  BinGrid grid = BinGrid::make(6.0, 6.0, 8.0, 1.0, 1.0, 0.05);
  CrossSectionAccumulator acc(grid, options_for({"phi"}));
  acc.add_sample(f);
  SetFields s = acc.finish();
  const io::SectionMap& phi = s.maps.at("phi");
  for (std::size_t i = 1; i + 1 < grid.ny; ++i)
    for (std::size_t k = 1; k + 1 < grid.nz; ++k) EXPECT_NEAR(phi(i, k), kPi / 6.0, 0.005 * kPi / 6.0);
}

// An FCC block of touching spheres (cube side a = √2 d, four spheres per cube), nx × ny × nz
// cubes, x periodic over nx cubes, the walls nz cubes apart, shifted by `offset`.
MeasurementFrame fcc_block(int nx, int ny, int nz, Vec3 offset) {
  const double a = std::sqrt(2.0);
  MeasurementFrame f;
  f.length = nx * a;
  f.width = nz * a;
  const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        for (const Vec3& b : basis)
          add_particle(f, {(i + b.x) * a + offset.x, (j + b.y) * a + offset.y, -0.5 * f.width + (k + b.z) * a + offset.z});
  return f;
}

TEST(CoarseGrain, FccVolumeFractionIs07405) {
  // φ = π/(3√2).
  const double a = std::sqrt(2.0), L = 4 * a, W = 4 * a;
  const MeasurementFrame f = fcc_block(4, 6, 4, {0.05, 0.21, 0.13});
  BinGrid grid = BinGrid::make(L, W, 6 * a, a, a, 0.05);
  CrossSectionAccumulator acc(grid, options_for({"phi"}));
  acc.add_sample(f);
  const SetFields set = acc.finish();
  const io::SectionMap& phi = set.maps.at("phi");
  const double expected = kPi / (3.0 * std::sqrt(2.0));
  EXPECT_NEAR(expected, 0.7405, 1e-4);
  for (std::size_t i = 1; i + 1 < grid.ny; ++i)
    for (std::size_t k = 1; k + 1 < grid.nz; ++k) EXPECT_NEAR(phi(i, k), expected, 0.005 * expected);
}

// The q6 family's 3D member: an FCC block (x periodic) reads Steinhardt's FCC value 0.57452 in the
// bins whose particles and their neighbours have whole shells (two bins in from the open faces).
TEST(CoarseGrain, FccBlockHasTheFccBondOrderInItsInteriorBins) {
  const double a = std::sqrt(2.0), L = 4 * a, W = 8 * a;
  const MeasurementFrame f = fcc_block(4, 8, 8, {0.0, 0.2, 0.2});
  BinGrid grid = BinGrid::make(L, W, 8 * a, a, a, 0.05);
  CrossSectionAccumulator acc(grid, options_for({"q6"}));
  acc.add_sample(f);
  const SetFields set = acc.finish();
  const io::SectionMap& q6_3d = set.maps.at("q6_3d");
  for (std::size_t i = 2; i + 2 < grid.ny; ++i)
    for (std::size_t k = 2; k + 2 < grid.nz; ++k) EXPECT_NEAR(q6_3d(i, k), 0.57452, 5e-5) << i << " " << k;
}

TEST(CoarseGrain, UniformlyMovingBlockHasNoStreamingStress) {
  MeasurementFrame f = simple_cubic(1.0, 5.0, 6, 5.0, {0.2, 0.3, 0.4}, {3.0, -0.5, 0.25});
  BinGrid grid = BinGrid::make(5.0, 5.0, 6.0, 1.0, 1.0, 0.05);
  CrossSectionAccumulator acc(grid, {});
  acc.add_sample(f);
  acc.add_sample(f);
  SetFields s = acc.finish();
  for (std::size_t i = 0; i < grid.ny; ++i) {
    for (std::size_t k = 0; k < grid.nz; ++k) {
      if (std::isnan(s.maps.at("vx")(i, k))) continue;
      EXPECT_NEAR(s.maps.at("vx")(i, k), 3.0, 1e-12);
      EXPECT_NEAR(s.maps.at("vz")(i, k), 0.25, 1e-12);
      for (const char* c : {"stress_xx", "stress_xy", "stress_yy", "stress_zz"})
        EXPECT_NEAR(s.maps.at(c)(i, k), 0.0, 1e-10) << c;
      // u = √((Σ w m |v|² − M |v̄|²)/(3M)) cancels to round-off under the root: with up to ~16
      // partial spheres per bin the sums carry ~16 ε |v|², so u ≲ √(16 ε/3) |v| ≈ 1.1e-7 here.
      EXPECT_LT(s.maps.at("u_rms")(i, k), std::sqrt(16.0 * 2.22e-16 / 3.0) * 3.1);
    }
  }
}

TEST(CoarseGrain, VerticalForceChainsGiveTheirNormalStress) {
  // Simple cubic lattice; every vertical bond carries a repulsive force F. Per unit volume there
  // is one such bond of length 1, so σyy = −F (compressive), the other components vanish, P = F/3.
  const double F = 2.5;
  MeasurementFrame f = simple_cubic(1.0, 6.0, 8, 6.0, {0.3, 0.0, 0.41});
  const std::size_t n = f.size();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      const Vec3 &xa = f.position[a], &xb = f.position[b];
      if (std::abs(xa.x - xb.x) < 1e-9 && std::abs(xa.z - xb.z) < 1e-9 && std::abs(xa.y - xb.y - 1.0) < 1e-9) {
        // a sits on top of b: the force on a from b points up, r = x_a − x_b = +ŷ.
        f.contacts.push_back({{0.0, F, 0.0}, {0.0, 1.0, 0.0}, xa, true});
      }
    }
  }
  BinGrid grid = BinGrid::make(6.0, 6.0, 8.0, 1.0, 1.0, 0.05);
  CrossSectionAccumulator acc(grid, options_for({"stress_yy", "stress_xy", "pressure", "mu"}));
  acc.add_sample(f);
  SetFields s = acc.finish();
  for (std::size_t i = 1; i + 2 < grid.ny; ++i) {
    for (std::size_t k = 0; k < grid.nz; ++k) {
      EXPECT_NEAR(s.maps.at("stress_yy")(i, k), -F, 1e-12);
      EXPECT_NEAR(s.maps.at("stress_xy")(i, k), 0.0, 1e-12);
      EXPECT_NEAR(s.maps.at("pressure")(i, k), F / 3.0, 1e-12);
      // τ = diag(−F/3, 2F/3, −F/3): |τ| = √(½ · 6F²/9) = F/√3, μ = |τ|/P = √3.
      EXPECT_NEAR(s.maps.at("mu")(i, k), std::sqrt(3.0), 1e-12);
    }
  }
}

TEST(CoarseGrain, WallContactsGiveTheWallTractionsOfTheirContactPointsBin) {
  // Two samples; per sample, on the wall z = −3 two contacts in the bin y ∈ [2, 3) pull each
  // particle back with f_x = −0.4 and push it off with f_z = 1.0 (+: into the channel), and on
  // z = +3 one contact in y ∈ [5, 6) with f = (−0.2, 0, −0.5). The strip is Lx Δy = 6 · 1, so
  // τw = 2 · 0.4 / 6 and σw = 2 · 1.0 / 6 on the first wall, 0.2 / 6 and 0.5 / 6 on the second;
  // the particle's centre may sit in another y bin than its contact point (it does for one).
  MeasurementFrame f = simple_cubic(1.0, 6.0, 8, 6.0, {0.3, 0.0, 0.41});
  const Vec3 a{1.0, 2.5, -2.5}, b{3.0, 3.4, -2.5}, c{2.0, 5.5, 2.5};
  f.contacts.push_back({{-0.4, 0.0, 1.0}, {0.0, 0.0, 0.5}, a, false, true});
  f.contacts.push_back({{-0.4, 0.0, 1.0}, {0.0, 0.9, 0.5}, b, false, true});  // contact point y = 2.5
  f.contacts.push_back({{-0.2, 0.0, -0.5}, {0.0, 0.0, -0.5}, c, false, true});
  f.contacts.push_back({{5.0, 0.0, 5.0}, {0.0, 1.0, 0.0}, c, false, false});  // a base contact: not the wall
  BinGrid grid = BinGrid::make(6.0, 6.0, 8.0, 1.0, 1.0, 0.05);
  CrossSectionAccumulator acc(grid, options_for({"stress_xz"}));
  acc.add_sample(f);
  acc.add_sample(f);
  SetFields s = acc.finish();
  const io::SectionMap& tau = s.wall.at("shear_stress");
  const io::SectionMap& normal = s.wall.at("normal_stress");
  ASSERT_EQ(tau.rows(), 8);
  ASSERT_EQ(tau.cols(), 2);
  for (Eigen::Index i = 0; i < 8; ++i) {
    EXPECT_NEAR(tau(i, 0), i == 2 ? 0.8 / 6.0 : 0.0, 1e-15) << i;
    EXPECT_NEAR(normal(i, 0), i == 2 ? 2.0 / 6.0 : 0.0, 1e-15) << i;
    EXPECT_NEAR(tau(i, 1), i == 5 ? 0.2 / 6.0 : 0.0, 1e-15) << i;
    EXPECT_NEAR(normal(i, 1), i == 5 ? 0.5 / 6.0 : 0.0, 1e-15) << i;
  }
  // Without a stress field nothing of the contacts is accumulated: no wall tractions either.
  CrossSectionAccumulator velocity_only(grid, options_for({"vx"}));
  velocity_only.add_sample(f);
  EXPECT_TRUE(velocity_only.finish().wall.empty());

  // A checkpoint of a set in progress written before the wall tractions were kept (its sums
  // without "wall_traction") resumes that set with everything else, and without wall tractions.
  granflow::testing::ScratchFolder dir;
  // Saves an accumulator as now (NAME_now.h5) and as before the wall sums were kept (NAME_old.h5).
  auto save_now_and_old = [&](const CrossSectionAccumulator& sums, const std::string& name) {
    save_now_and_without(sums, dir, name, {"wall_traction"});
  };
  save_now_and_old(acc, "set");
  CrossSectionAccumulator resumed(grid, options_for({"stress_xz"}));
  resumed.load(io::Hdf5Reader(dir.file("set_old.h5"), "test", 1), "/set");
  const SetFields without = resumed.finish();
  EXPECT_TRUE(without.wall.empty());
  EXPECT_TRUE(without.maps.at("stress_xz").isApprox(s.maps.at("stress_xz")));
  // Its next checkpoint leaves the partial wall sums out, so a second resume still goes without.
  {
    io::Hdf5Writer again(dir.file("again.h5"), "test", 1);
    resumed.save(again, "/set");
    again.close();
  }
  CrossSectionAccumulator twice(grid, options_for({"stress_xz"}));
  twice.load(io::Hdf5Reader(dir.file("again.h5"), "test", 1), "/set");
  EXPECT_TRUE(twice.finish().wall.empty());
  resumed.load(io::Hdf5Reader(dir.file("set_now.h5"), "test", 1), "/set");
  EXPECT_TRUE(resumed.finish().wall.at("shear_stress") == tau);

  // A set that had not begun when such a checkpoint was written (no samples: a finished run
  // resumed for more sets) loses nothing: its wall sums start with its first sample.
  save_now_and_old(CrossSectionAccumulator(grid, options_for({"stress_xz"})), "empty");
  CrossSectionAccumulator fresh(grid, options_for({"stress_xz"}));
  fresh.load(io::Hdf5Reader(dir.file("empty_old.h5"), "test", 1), "/set");
  fresh.add_sample(f);
  fresh.add_sample(f);
  EXPECT_TRUE(fresh.finish().wall.at("shear_stress") == tau);
}

// A checkpoint of a set in progress written before Ψ2 and N_b were kept (no "psi2_sum",
// "neighbour_sum") resumes with q6 as it was and the two diagnostics NaN; one that had not begun
// loses nothing.
TEST(CoarseGrain, CheckpointWithoutTheAnisotropySumsResumes) {
  MeasurementFrame f = testing::hexagonal_layer(10.0, 8, 2.4, 0.3, 0.1);
  BinGrid grid = BinGrid::make(10.0, f.width, 4.0, 1.0, f.width / 4, 0.05);
  granflow::testing::ScratchFolder dir;
  auto save_old = [&](const CrossSectionAccumulator& sums, const std::string& name) {
    save_now_and_without(sums, dir, name, {"psi2_sum", "neighbour_sum"});
  };
  CrossSectionAccumulator acc(grid, options_for({"q6"}));
  acc.add_sample(f);
  const SetFields s = acc.finish();
  EXPECT_NEAR(s.maps.at("q6_psi2")(2, 1), 0.0, 1e-9);
  EXPECT_NEAR(s.maps.at("q6_in_layer_neighbours")(2, 1), 6.0, 1e-12);
  save_old(acc, "set");
  CrossSectionAccumulator resumed(grid, options_for({"q6"}));
  resumed.load(io::Hdf5Reader(dir.file("set_old.h5"), "test", 1), "/set");
  const SetFields without = resumed.finish();
  // Equal where defined, NaN in the same (empty) bins.
  auto same = [](const io::SectionMap& a, const io::SectionMap& b) {
    return (a.array().isNaN() == b.array().isNaN()).all() &&
           (a.array().isNaN().select(0.0, a.array() - b.array())).abs().maxCoeff() < 1e-12;
  };
  EXPECT_TRUE(same(without.maps.at("q6"), s.maps.at("q6")));
  EXPECT_TRUE(without.maps.at("q6_psi2").array().isNaN().all());
  EXPECT_TRUE(without.maps.at("q6_in_layer_neighbours").array().isNaN().all());
  save_old(CrossSectionAccumulator(grid, options_for({"q6"})), "empty");
  CrossSectionAccumulator fresh(grid, options_for({"q6"}));
  fresh.load(io::Hdf5Reader(dir.file("empty_old.h5"), "test", 1), "/set");
  fresh.add_sample(f);
  EXPECT_TRUE(same(fresh.finish().maps.at("q6_in_layer_neighbours"), s.maps.at("q6_in_layer_neighbours")));
}

// The same for the sums of q6_3d (checkpoints written before it was measured): a begun set writes
// q6_3d as NaN and keeps every other order map, a set not yet begun measures it from its first
// sample; a later save of the begun set still lacks the sums, so its next resume knows it too.
TEST(CoarseGrain, CheckpointWithoutTheCrystallineOrderSumsResumes) {
  MeasurementFrame f = testing::hexagonal_layer(10.0, 8, 2.4, 0.3, 0.1);
  BinGrid grid = BinGrid::make(10.0, f.width, 4.0, 1.0, f.width / 4, 0.05);
  granflow::testing::ScratchFolder dir;
  CrossSectionAccumulator acc(grid, options_for({"q6"}));
  acc.add_sample(f);
  const SetFields s = acc.finish();
  ASSERT_TRUE(std::isfinite(s.maps.at("q6_3d")(2, 1)));
  save_now_and_without(acc, dir, "set", {"crystal_sum", "crystal_count"});
  CrossSectionAccumulator resumed(grid, options_for({"q6"}));
  resumed.load(io::Hdf5Reader(dir.file("set_old.h5"), "test", 1), "/set");
  const SetFields without = resumed.finish();
  EXPECT_TRUE(without.maps.at("q6_3d").array().isNaN().all());
  EXPECT_EQ(without.maps.at("q6_in_layer_neighbours")(2, 1), s.maps.at("q6_in_layer_neighbours")(2, 1));
  {
    io::Hdf5Writer again(dir.file("again.h5"), "test", 1);
    resumed.save(again, "/set");
    again.close();
  }
  EXPECT_FALSE(io::Hdf5Reader(dir.file("again.h5"), "test", 1).has("/set/crystal_sum"));
  save_now_and_without(CrossSectionAccumulator(grid, options_for({"q6"})), dir, "empty", {"crystal_sum", "crystal_count"});
  CrossSectionAccumulator fresh(grid, options_for({"q6"}));
  fresh.load(io::Hdf5Reader(dir.file("empty_old.h5"), "test", 1), "/set");
  fresh.add_sample(f);
  EXPECT_EQ(fresh.finish().maps.at("q6_3d")(2, 1), s.maps.at("q6_3d")(2, 1));
}

TEST(CoarseGrain, SegmentFractionsSumToOneInsideTheGrid) {
  BinGrid grid = BinGrid::make(10.0, 6.0, 10.0, 0.5, 0.3, 0.05);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uy(1.0, 9.0), uz(-2.0, 2.0), step(-1.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    double ya = uy(rng), za = uz(rng);
    double sum = 0.0;
    split_segment_over_bins(grid, ya, za, ya + step(rng), za + step(rng), [&](std::size_t, std::size_t, double fr) { sum += fr; });
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

TEST(CoarseGrain, HexagonalLayerHasQ6OneInEveryOccupiedBin) {
  MeasurementFrame f = testing::hexagonal_layer(10.0, 8, 2.4, 0.3, 0.1);
  BinGrid grid = BinGrid::make(10.0, f.width, 4.0, 1.0, f.width / 4, 0.05);
  CrossSectionAccumulator acc(grid, options_for({"q6", "q6_local"}));
  acc.add_sample(f);
  SetFields s = acc.finish();
  int occupied = 0;
  for (std::size_t k = 0; k < grid.nz; ++k) {
    if (std::isnan(s.maps.at("q6")(2, k))) continue;
    ++occupied;
    EXPECT_NEAR(s.maps.at("q6")(2, k), 1.0, 1e-9);
    EXPECT_NEAR(s.maps.at("q6_local")(2, k), 1.0, 1e-9);
    EXPECT_EQ(s.maps.at("q6_excluded_fraction")(2, k), 0.0);
  }
  EXPECT_EQ(occupied, int(grid.nz));
}

// Independent random layers: each sample's bin mean Ψ is a sum of random phasors, so q6_local
// sits at its Rayleigh floor √(π⟨|ψ|²⟩/(4n)), while the coherent q6 averages the phases away
// as 1/√S. Tolerances: with 20 bins × S samples the estimate of a Rayleigh mean has a relative
// standard error ≈ 0.52/√(20 S); 10 % covers more than 4σ at S = 64.
TEST(CoarseGrain, RandomLayersSitAtTheNoiseFloors) {
  std::mt19937_64 rng(17);
  BinGrid grid = BinGrid::make(20.0, 10.0, 5.0, 1.0, 1.0, 0.05);
  auto run = [&](int samples) {
    CrossSectionAccumulator acc(grid, options_for({"q6", "q6_local"}));
    for (int s = 0; s < samples; ++s) {
      MeasurementFrame f = testing::random_layer(20.0, 10.0, 180, 2.5, rng);
      acc.add_sample(f);
    }
    return acc.finish();
  };
  double q6_at[2] = {0, 0};
  int index = 0;
  for (int samples : {16, 256}) {
    SetFields s = run(samples);
    double q6 = 0, q6_local = 0, floor_q6 = 0, floor_local = 0;
    for (std::size_t k = 0; k < grid.nz; ++k) {
      q6 += s.maps.at("q6")(2, k);
      q6_local += s.maps.at("q6_local")(2, k);
      floor_q6 += s.maps.at("q6_noise_floor")(2, k);
      floor_local += s.maps.at("q6_local_noise_floor")(2, k);
    }
    EXPECT_NEAR(q6_local / floor_local, 1.0, 0.1) << samples;
    EXPECT_NEAR(q6 / floor_q6, 1.0, 0.35) << samples;  // only 10 bins, one S each: ±35 % is ~3σ
    q6_at[index++] = q6 / double(grid.nz);
  }
  // 16× the samples: q6 falls by √16 = 4 (ratio ±30 %: it is a ratio of two noisy means).
  EXPECT_NEAR(q6_at[0] / q6_at[1], 4.0, 1.2);
}

// The anisotropy diagnostics on realistic layers, two sets of one kind stacked 1 d apart in y
// (bins 1 d high, so each layer fills its own row), cut-off 1.4 d, 16 samples of fresh frames:
// the bulk means of q6, ψ2 and n_b over the rows' bins away from the walls.
struct OrderReading {
  double q6 = 0, psi2 = 0, neighbours = 0;
};
template <class Make>
OrderReading read_order(Make&& make, double length, double width, double dz, bool wall_column) {
  BinGrid grid = BinGrid::make(length, width, 4.0, 1.0, dz, 0.05);
  CoarseGrainOptions o = options_for({"q6"});
  o.q6_rule = {1.4, 0.1};
  CrossSectionAccumulator acc(grid, o);
  for (int s = 0; s < 16; ++s) {
    MeasurementFrame f;
    for (double y : {1.5, 2.5}) {
      MeasurementFrame one = make(y);
      f.length = one.length, f.width = one.width;
      for (std::size_t j = 0; j < one.size(); ++j) add_particle(f, one.position[j]);
    }
    acc.add_sample(f);
  }
  SetFields set = acc.finish();
  OrderReading r;
  int n = 0;
  for (std::size_t i : {1, 2})
    for (std::size_t k = 0; k < grid.nz; ++k) {
      if (wall_column ? k != 0 : (k == 0 || k + 1 == grid.nz)) continue;
      r.q6 += set.maps.at("q6")(i, k);
      r.psi2 += set.maps.at("q6_psi2")(i, k);
      r.neighbours += set.maps.at("q6_in_layer_neighbours")(i, k);
      ++n;
    }
  r.q6 /= n, r.psi2 /= n, r.neighbours /= n;
  return r;
}

// Ordered means q6 high AND ψ2 low AND n_b ≥ 4.5 (docs/physics.md "Bond-orientational order q6").
bool hexagonally_ordered(const OrderReading& r) { return r.q6 > 0.5 && r.psi2 < 0.2 && r.neighbours >= 4.5; }

TEST(CoarseGrain, AnisotropyTellsHexagonalOrderFromStringsWallsAndDisorder) {
  std::mt19937_64 rng(11);
  // A hexagonal layer with thermal noise σ = 0.06 d.
  OrderReading hex = read_order([&](double y) { return testing::noisy_hexagonal_layer(20.0, 20, y, 0.06, rng); }, 20.0,
                                20 * std::sqrt(3.0) / 2.0 + 2.0, (20 * std::sqrt(3.0) / 2.0 + 2.0) / 6, false);
  // Strings along x 1.7 d apart (no bonds between them).
  OrderReading strings =
      read_order([&](double y) { return testing::string_layer(20.0, 18.0, 1.7, y, 0.05, rng); }, 20.0, 18.0, 3.0, false);
  // A dense disordered layer (area fraction 0.72).
  OrderReading disordered = read_order(
      [&](double y) { return testing::disordered_dense_layer(20.0, 18.0, 330, y, 0.03, rng); }, 20.0, 18.0, 3.0, false);
  // The same against a flat wall: the wall row's particles, in the first 1 d column.
  OrderReading wall = read_order(
      [&](double y) { return testing::disordered_layer_at_a_wall(20.0, 18.0, 310, y, 0.03, rng); }, 20.0, 18.0, 1.0, true);
  for (auto [name, r] : {std::pair{"hexagonal", hex}, {"strings", strings}, {"disordered", disordered}, {"wall", wall}})
    std::printf("%-10s q6 %.3f  psi2 %.3f  n_b %.2f\n", name, r.q6, r.psi2, r.neighbours);
  EXPECT_GT(hex.q6, 0.7);
  EXPECT_LT(hex.psi2, 0.1);
  EXPECT_NEAR(hex.neighbours, 6.0, 0.3);
  EXPECT_GT(strings.q6, 0.5);
  EXPECT_GT(strings.psi2, 0.8);
  EXPECT_NEAR(strings.neighbours, 2.0, 0.3);
  EXPECT_LT(disordered.q6, 0.15);
  EXPECT_LT(disordered.psi2, 0.15);
  EXPECT_GT(wall.q6, 0.3);
  EXPECT_GE(wall.neighbours, 3.0);
  EXPECT_LE(wall.neighbours, 4.2);
  EXPECT_TRUE(hexagonally_ordered(hex));
  EXPECT_FALSE(hexagonally_ordered(strings));
  EXPECT_FALSE(hexagonally_ordered(disordered));
  EXPECT_FALSE(hexagonally_ordered(wall));
}

}  // namespace
}  // namespace granflow::dem
