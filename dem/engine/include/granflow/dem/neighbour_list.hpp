#pragma once
// Cell list + Verlet neighbour list with a skin (LAMMPS "neighbor SKIN bin", half list,
// newton on). At each rebuild the particles are wrapped into the periodic x range, re-sorted in
// cell order (so neighbours are near each other in memory), and every pair closer than
// r_i + r_j + skin is listed once, as a compact entry that carries its contact history. Flowing
// particles near the base get a second list of base spheres. Histories of touching contacts are
// carried across rebuilds by permanent particle id. The list stays valid while no particle has
// moved more than skin/2 since the rebuild (two particles then approach by at most the skin).
//
// The cells are one cutoff high, and y is the slowest index of the cell order, so the particles
// come in horizontal layers of cells, and every listed partner of a particle lies in its own
// layer or the next one up. Threads that work on runs of layers therefore write to the same
// particles only where one run ends below the next one's first layer (simulation.cpp).
#include <cstdint>
#include <vector>

#include "granflow/dem/bumpy_base.hpp"
#include "granflow/dem/particle_state.hpp"

namespace granflow::dem {

// A neighbour j of particle i (j > i in the half list): x_i − x_j − image·Lx is their separation
// for the list's lifetime. sqrt_m_eff = √(m_i m_j/(m_i + m_j)) saves the hot loop a division
// and a square root (the dashpot is a_n √kn · sqrt_m_eff). shear is the tangential history Δs
// of i against j; all zero when the pair is not touching.
struct PairEntry {
  std::int32_t j;
  std::int32_t image;
  double sqrt_m_eff;
  double shear[3];
};

// A base sphere k near particle i, with i's history against it.
struct BaseEntry {
  std::int32_t k;
  std::int32_t image;
  double shear[3];
};

class NeighbourList {
 public:
  // Rebuilds everything (see above): permutes `state` into cell order. Lx is the periodic length,
  // Lz the width (walls at ±Lz/2), skin the Verlet skin, threads the number of threads to split
  // the work for (split_work).
  void build(ParticleState& state, const BumpyBase& base, double Lx, double Lz, double skin, int threads);
  // Splits the layers among the threads in consecutive runs of equal work (one unit per particle
  // and per list entry, and more per touching pair): thread_layers.
  void split_work(int threads);

  // Pairs of particle i: pairs[pair_offset[i] .. pair_offset[i+1]).
  std::vector<std::int32_t> pair_offset;
  std::vector<PairEntry> pairs;
  std::vector<std::int32_t> base_offset;
  std::vector<BaseEntry> base_pairs;
  // Layer L holds the particles [layer_begin[L], layer_begin[L+1]).
  std::vector<std::int32_t> layer_begin;
  // Thread t works on the layers [thread_layers[t], thread_layers[t+1]).
  std::vector<std::int32_t> thread_layers;
  // Positions at the rebuild, for the displacement test.
  std::vector<double> x0, y0, z0;
  double skin = 0.0;
  std::int64_t builds = 0;

 private:
  std::vector<std::int32_t> cell_of_, cell_start_, order_, index_of_id_;
  std::vector<std::int32_t> base_cell_start_, base_sorted_;
};

}  // namespace granflow::dem
