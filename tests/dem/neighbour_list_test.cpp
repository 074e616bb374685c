// NeighbourList against an O(N²) search: the list holds exactly the pairs closer than
// r_i + r_j + skin (and the particle–base pairs closer than r_i + r_base + skin), with the
// minimum image in the periodic x, each pair once; the same after a rebuild in which particles
// moved (some across x = Lx); and the histories of touching contacts carried by permanent id
// through the rebuild (neighbour_list.hpp), with the sign of the new owner's view.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "dem_test_models.hpp"
#include "granflow/dem/neighbour_list.hpp"

namespace granflow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSkin = 0.2;  // the Model default

struct Box {
  double Lx, Lz, height;
};

double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

double packing_fraction(const ParticleState& s, const Box& box) {
  double v = 0.0;
  for (double r : s.radius) v += sphere_volume(r);
  return v / (box.Lx * box.height * box.Lz);
}

// A dense polydisperse bed: a jittered FCC lattice of diameters uniform in [d_lo, d_hi] (by
// default [0.9, 1.1], mean d³ ≈ 1.01), cubic cell a, n_x × n_y × n_z cells with basis offsets in {a/4, 3a/4}. The lattice
// fills the box Lx = n_x a (periodic), height n_y a above y0, width Lz = n_z a, so
// φ = 4 (π/6) <d³> / a³; a = 1.55 gives φ ≈ 0.57. The whole set is then shifted by −a/3 in x,
// so that some unwrapped x lie below 0 and the nearest columns straddle x = 0 ≡ Lx.
ParticleState dense_bed(std::uint64_t seed, Box& box, double y0, double d_lo = 0.9, double d_hi = 1.1) {
  const double a = 1.55;
  const int nx = 5, ny = 4, nz = 4;
  box = {nx * a, nz * a, ny * a};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05), diameter(d_lo, d_hi);
  const double basis[4][3] = {{0.25, 0.25, 0.25}, {0.75, 0.75, 0.25}, {0.75, 0.25, 0.75}, {0.25, 0.75, 0.75}};
  ParticleState s;
  std::int64_t id = 0;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        for (const auto& b : basis)
          s.add(id++, (i + b[0]) * a - a / 3.0 + jitter(rng), y0 + (j + b[1]) * a + jitter(rng),
                -0.5 * box.Lz + (k + b[2]) * a + jitter(rng), diameter(rng), io::kParticleDensity);
  return s;
}

// A dilute gas: spheres of diameters in [0.9, 1.1] added at random positions not overlapping
// those already in s until there are n (random sequential addition, far from jamming at φ ≈ 0.05).
ParticleState dilute_gas(std::uint64_t seed, const Box& box, std::size_t n, double y0, ParticleState s) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), diameter(0.9, 1.1);
  while (s.size() < n) {
    const double d = diameter(rng), r = 0.5 * d;
    const double x = box.Lx * unit(rng), y = y0 + r + (box.height - d) * unit(rng);
    const double z = -0.5 * box.Lz + r + (box.Lz - d) * unit(rng);
    bool free = true;
    for (std::size_t i = 0; i < s.size() && free; ++i) {
      double dx = x - s.x[i];
      dx -= box.Lx * std::round(dx / box.Lx);
      const double dy = y - s.y[i], dz = z - s.z[i], c = r + s.radius[i];
      free = dx * dx + dy * dy + dz * dz >= c * c;
    }
    if (free) s.add(static_cast<std::int64_t>(s.size()), x, y, z, d, io::kParticleDensity);
  }
  return s;
}

// A floor of fixed unit spheres on a square lattice at y = −0.5 spanning x ∈ [0, Lx), with
// whole-width rows in z (the base tiles the periodic x like the bumpy base does).
BumpyBase floor_of(const Box& box) {
  BumpyBase b;
  const int nx = static_cast<int>(std::round(box.Lx)), nz = static_cast<int>(std::floor(box.Lz));
  for (int i = 0; i < nx; ++i)
    for (int k = 0; k < nz; ++k)
      b.x.push_back((i + 0.5) * box.Lx / nx), b.y.push_back(-0.5), b.z.push_back(-0.5 * box.Lz + (k + 0.5) * box.Lz / nz);
  return b;
}

// x_i − x_j reduced to the minimum image, |dx| ≤ Lx/2.
double minimum_image(double dx, double Lx) { return dx - Lx * std::round(dx / Lx); }

using IdPair = std::pair<std::int64_t, std::int64_t>;  // (smaller id, larger id)
using BasePair = std::pair<std::int64_t, std::int32_t>;  // (particle id, base index)

IdPair key(std::int64_t a, std::int64_t b) { return {std::min(a, b), std::max(a, b)}; }

struct Pairs {
  std::set<IdPair> particles;
  std::set<BasePair> base;
  int across_x = 0;  // particle pairs whose raw |x_i − x_j| exceeds Lx/2 (so joined through x = 0 ≡ Lx)
};

// Every pair closer than the list cutoff, by trying all of them.
Pairs brute_force(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                  const ParticleState& s, const BumpyBase& base, double Lx, double skin) {
  Pairs p;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const double raw = x[i] - x[j], dx = minimum_image(raw, Lx), dy = y[i] - y[j], dz = z[i] - z[j];
      const double cut = s.radius[i] + s.radius[j] + skin;
      if (dx * dx + dy * dy + dz * dz < cut * cut) {
        p.particles.insert(key(s.id[i], s.id[j]));
        if (std::abs(raw) > 0.5 * Lx) ++p.across_x;
      }
    }
    for (std::size_t k = 0; k < base.size(); ++k) {
      const double dx = minimum_image(x[i] - base.x[k], Lx), dy = y[i] - base.y[k], dz = z[i] - base.z[k];
      const double cut = s.radius[i] + base.radius + skin;
      if (dx * dx + dy * dy + dz * dz < cut * cut) p.base.insert({s.id[i], static_cast<std::int32_t>(k)});
    }
  }
  return p;
}

// The list's pairs by id, checking each entry on the way: a partner other than i, listed once,
// with the image that makes x_i − x_j − image·Lx the minimum-image separation.
Pairs listed(const NeighbourList& list, const ParticleState& s, const BumpyBase& base, double Lx) {
  Pairs p;
  std::size_t entries = 0, base_entries = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::int32_t a = list.pair_offset[i]; a < list.pair_offset[i + 1]; ++a) {
      const PairEntry& e = list.pairs[static_cast<std::size_t>(a)];
      const auto j = static_cast<std::size_t>(e.j);
      EXPECT_NE(j, i);
      const double raw = s.x[i] - s.x[j];
      EXPECT_NEAR(raw - e.image * Lx, minimum_image(raw, Lx), 1e-12) << s.id[i] << " " << s.id[j];
      p.particles.insert(key(s.id[i], s.id[j]));
      ++entries;
    }
    for (std::int32_t a = list.base_offset[i]; a < list.base_offset[i + 1]; ++a) {
      const BaseEntry& e = list.base_pairs[static_cast<std::size_t>(a)];
      const auto k = static_cast<std::size_t>(e.k);
      const double raw = s.x[i] - base.x[k];
      EXPECT_NEAR(raw - e.image * Lx, minimum_image(raw, Lx), 1e-12);
      p.base.insert({s.id[i], e.k});
      ++base_entries;
    }
  }
  EXPECT_EQ(entries, p.particles.size()) << "a pair listed twice";
  EXPECT_EQ(base_entries, p.base.size()) << "a base pair listed twice";
  return p;
}

void expect_exactly_the_pairs_in_range(const NeighbourList& list, const ParticleState& s, const BumpyBase& base,
                                       double Lx) {
  ASSERT_EQ(list.pair_offset.size(), s.size() + 1);
  for (double x : s.x) {  // wrapped into the periodic range at the build
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, Lx);
  }
  const Pairs expected = brute_force(s.x, s.y, s.z, s, base, Lx, list.skin);
  const Pairs got = listed(list, s, base, Lx);
  EXPECT_EQ(got.particles, expected.particles);
  EXPECT_EQ(got.base, expected.base);
}

// The rebuild criterion of the time loop (simulation.cpp): some particle moved more than skin/2
// since the last build.
bool rebuild_due(const NeighbourList& list, const ParticleState& s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double ex = s.x[i] - list.x0[i], ey = s.y[i] - list.y0[i], ez = s.z[i] - list.z0[i];
    if (ex * ex + ey * ey + ez * ez > 0.25 * list.skin * list.skin) return true;
  }
  return false;
}

TEST(NeighbourList, DenseBedHoldsExactlyThePairsInRangeAcrossThePeriodicBoundary) {
  Box box{};
  ParticleState s = dense_bed(3, box, 0.1);
  const double phi = packing_fraction(s, box);
  EXPECT_GT(phi, 0.55);
  EXPECT_LT(phi, 0.60);
  const BumpyBase base = floor_of(box);
  const Pairs before = brute_force(s.x, s.y, s.z, s, base, box.Lx, kSkin);  // on the unwrapped positions
  NeighbourList list;
  list.build(s, base, box.Lx, box.Lz, kSkin, 1);
  expect_exactly_the_pairs_in_range(list, s, base, box.Lx);
  // Wrapping and sorting change no pair; the scene is dense (twelve neighbours in range per
  // particle in a perfect FCC bed at this cutoff, somewhat fewer with the jitter: more than four
  // pairs per particle) and has many pairs through x = 0 ≡ Lx and with the base.
  EXPECT_EQ(listed(list, s, base, box.Lx).particles, before.particles);
  EXPECT_GT(before.particles.size(), 4 * s.size());
  EXPECT_GT(before.across_x, 40);
  EXPECT_GT(before.base.size(), 40u);
  std::printf("[ neighbours ] dense: N %zu, phi %.3f, %zu pairs (%d through x = 0), %zu base pairs\n", s.size(), phi,
              before.particles.size(), before.across_x, before.base.size());
}

TEST(NeighbourList, DiluteGasHoldsExactlyThePairsInRange) {
  const Box box{12.0, 8.0, 10.0};
  // Pairs of unit spheres on both sides of x = 0 ≡ Lx, cutoff 1 + skin = 1.2, at distances
  // through the boundary of √(0.02² + 1) (x = 0.02 and x = Lx − 1e-12, one above the other), 0.9
  // (one unwrapped x below 0), 1.15 (in range) and 1.25 (out); then the random gas around them.
  ParticleState seeded;
  const double xa[] = {0.02, -0.05, 0.3, 0.4}, xb[] = {box.Lx - 1e-12, box.Lx - 0.95, box.Lx - 0.85, box.Lx - 0.85};
  for (int m = 0; m < 4; ++m) {
    const double y = 1.0 + 2.0 * m, z = -2.0 + 1.3 * m;
    seeded.add(2 * m, xa[m], y, z, 1.0, io::kParticleDensity);
    seeded.add(2 * m + 1, xb[m], m == 0 ? y + 1.0 : y, z, 1.0, io::kParticleDensity);
  }
  ParticleState s = dilute_gas(5, box, 90, 0.0, seeded);
  const double phi = packing_fraction(s, box);
  EXPECT_GT(phi, 0.04);
  EXPECT_LT(phi, 0.06);
  const BumpyBase base = floor_of(box);
  const Pairs before = brute_force(s.x, s.y, s.z, s, base, box.Lx, kSkin);
  NeighbourList list;
  list.build(s, base, box.Lx, box.Lz, kSkin, 2);
  expect_exactly_the_pairs_in_range(list, s, base, box.Lx);
  EXPECT_GT(before.particles.size(), 0u);
  EXPECT_LT(before.particles.size(), s.size());  // dilute: fewer pairs than particles
  for (std::int64_t m = 0; m < 4; ++m) EXPECT_EQ(before.particles.count({2 * m, 2 * m + 1}), m < 3 ? 1u : 0u) << m;
  EXPECT_GE(before.across_x, 3);
  std::printf("[ neighbours ] dilute: N %zu, phi %.3f, %zu pairs (%d through x = 0), %zu base pairs\n", s.size(), phi,
              before.particles.size(), before.across_x, before.base.size());
}

// Histories in the owner's view, antisymmetric in the pair (Δs_ji = −Δs_ij) and distinct per
// pair and component, so a value carried to the wrong pair, component or sign shows.
double pair_history(std::int64_t owner, std::int64_t partner, int component) {
  const double sign = owner < partner ? 1.0 : -1.0;
  return sign * (1e-3 * (component + 1) + 1e-6 * static_cast<double>(std::min(owner, partner)) +
                 1e-9 * static_cast<double>(std::max(owner, partner)));
}
double base_history(std::int64_t owner, std::int32_t k, int component) {
  return 1e-3 * (component + 1) + 1e-6 * static_cast<double>(owner) + 1e-9 * k;
}
// A pair is given a history (touching) or left at zero (in range, not touching) by its ids.
bool touching(std::int64_t a, std::int64_t b) { return (a + 2 * b) % 3 != 0; }

TEST(NeighbourList, RebuildAfterMotionAcrossTheBoundaryFindsThePairsAndCarriesTheHistories) {
  Box box{};
  ParticleState s = dense_bed(7, box, 0.1);
  const BumpyBase base = floor_of(box);
  NeighbourList list;
  list.build(s, base, box.Lx, box.Lz, kSkin, 2);
  const auto builds = list.builds;

  // Give a history to two thirds of the pairs and base pairs (as the force loop would for the
  // touching ones) and remember them by id.
  std::map<IdPair, std::int64_t> pair_before;  // the pairs given a history → the id of their owner
  std::set<BasePair> base_before;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::int32_t a = list.pair_offset[i]; a < list.pair_offset[i + 1]; ++a) {
      PairEntry& e = list.pairs[static_cast<std::size_t>(a)];
      const std::int64_t idi = s.id[i], idj = s.id[static_cast<std::size_t>(e.j)];
      if (!touching(std::min(idi, idj), std::max(idi, idj))) continue;
      for (int c = 0; c < 3; ++c) e.shear[c] = pair_history(idi, idj, c);
      pair_before[key(idi, idj)] = idi;
    }
    for (std::int32_t a = list.base_offset[i]; a < list.base_offset[i + 1]; ++a) {
      BaseEntry& e = list.base_pairs[static_cast<std::size_t>(a)];
      if (!touching(s.id[i], e.k)) continue;
      for (int c = 0; c < 3; ++c) e.shear[c] = base_history(s.id[i], e.k, c);
      base_before.insert({s.id[i], e.k});
    }
  }

  // Motion between rebuilds: a drift of 0.35 along x (the columns near Lx leave the periodic
  // range; x is unwrapped between rebuilds) and independent steps of up to 0.08 per component,
  // so pairs leave and enter the range.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> step(-0.08, 0.08);
  int crossed = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.x[i] += 0.35 + step(rng), s.y[i] += step(rng), s.z[i] += step(rng);
    if (s.x[i] >= box.Lx) ++crossed;
  }
  EXPECT_GT(crossed, 10);
  ASSERT_TRUE(rebuild_due(list, s));
  const Pairs old_range = listed(list, s, base, box.Lx);
  list.build(s, base, box.Lx, box.Lz, kSkin, 2);
  EXPECT_EQ(list.builds, builds + 1);
  expect_exactly_the_pairs_in_range(list, s, base, box.Lx);
  const Pairs new_range = listed(list, s, base, box.Lx);

  // Some pairs left the range and some entered it.
  int left = 0, entered = 0;
  for (const IdPair& p : old_range.particles) left += new_range.particles.count(p) == 0;
  for (const IdPair& p : new_range.particles) entered += old_range.particles.count(p) == 0;
  EXPECT_GT(left, 0);
  EXPECT_GT(entered, 0);

  // Every pair still in range has its history, in the view of its new owner (whichever of the
  // two the new list files it under); every other entry starts at zero.
  int carried = 0, flipped = 0, carried_base = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::int32_t a = list.pair_offset[i]; a < list.pair_offset[i + 1]; ++a) {
      const PairEntry& e = list.pairs[static_cast<std::size_t>(a)];
      const std::int64_t idi = s.id[i], idj = s.id[static_cast<std::size_t>(e.j)];
      const auto old = pair_before.find(key(idi, idj));
      const bool had = old != pair_before.end();
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(e.shear[c], had ? pair_history(idi, idj, c) : 0.0) << idi << " " << idj << " " << c;
      if (!had) continue;
      ++carried;
      flipped += old->second != idi;  // filed under the other end now: the history changed sign
    }
    for (std::int32_t a = list.base_offset[i]; a < list.base_offset[i + 1]; ++a) {
      const BaseEntry& e = list.base_pairs[static_cast<std::size_t>(a)];
      const bool had = base_before.count({s.id[i], e.k}) > 0;
      for (int c = 0; c < 3; ++c) EXPECT_EQ(e.shear[c], had ? base_history(s.id[i], e.k, c) : 0.0);
      carried_base += had;
    }
  }
  EXPECT_GT(carried, static_cast<int>(pair_before.size() / 2));
  EXPECT_GT(flipped, 0);
  EXPECT_GT(carried_base, static_cast<int>(base_before.size() / 4));
  std::printf("[ neighbours ] rebuild: %d crossed x = Lx, %d pairs left and %d entered the range, %d of %zu histories "
              "carried (%d under the other end), %d of %zu base histories\n",
              crossed, left, entered, carried, pair_before.size(), flipped, carried_base, base_before.size());
}

TEST(NeighbourList, ListOfARunningSimulationMatchesTheSearchAtItsLastRebuild) {
  // The time loop's own rebuilds (the skin/2 criterion): between rebuilds the list holds
  // exactly the pairs in range at the positions of the last rebuild (x0, y0, z0, which are in the
  // current order), and every pair touching now (closer than r_i + r_j) is in it.
  Box box{};
  ParticleState s = dense_bed(13, box, 0.2, 0.85, 0.95);  // smaller: no overlap at the start
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = static_cast<double>(i);
    s.vx[i] = 1.5 + 0.5 * std::sin(1.7 * t), s.vy[i] = 0.3 * std::cos(2.3 * t);
  }
  const BumpyBase base = floor_of(box);
  Model model = testing::l3_model(0.88, 0.5, 0.0, box.Lx, box.Lz);
  model.gravity = {0.0, -1.0, 0.0};
  Simulation sim(model, std::move(s), base, 1);
  for (int chunk = 0; chunk < 6; ++chunk) {
    sim.step(500);
    const ParticleState& p = sim.particles();
    const NeighbourList& list = sim.neighbours();
    const Pairs expected = brute_force(list.x0, list.y0, list.z0, p, base, box.Lx, list.skin);
    const Pairs got = listed(list, p, base, box.Lx);
    EXPECT_EQ(got.particles, expected.particles) << "after " << 500 * (chunk + 1) << " steps";
    EXPECT_EQ(got.base, expected.base) << "after " << 500 * (chunk + 1) << " steps";
    const Pairs touching_now = brute_force(p.x, p.y, p.z, p, base, box.Lx, 0.0);
    for (const IdPair& q : touching_now.particles) EXPECT_EQ(got.particles.count(q), 1u) << q.first << " " << q.second;
    for (const BasePair& q : touching_now.base) EXPECT_EQ(got.base.count(q), 1u) << q.first << " " << q.second;
  }
  EXPECT_GT(sim.neighbours().builds, 3);
  std::printf("[ neighbours ] simulation: %lld builds in 3000 steps\n", static_cast<long long>(sim.neighbours().builds));
}

}  // namespace
}  // namespace granflow::dem
