// Cell list, cell-order sort and Verlet lists with carried contact histories.
#include "granflow/dem/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

// A touching contact before the rebuild, filed under its owner (the particle whose list will
// hold it): partner is a particle id or a base index, shear the owner's history.
struct OldContact {
  std::int64_t partner;
  double shear[3];
};

bool touching(const double* s) { return s[0] != 0.0 || s[1] != 0.0 || s[2] != 0.0; }

// The extra work of a touching pair or base contact (its history is not zero) over one that is
// only listed: the weight that balanced two threads best on the μpw = 0.15 training scene
// (docs/numerics.md).
constexpr double kTouchingPairWork = 6.0;

// Old contacts grouped by owner's new index (CSR).
struct OldContacts {
  std::vector<std::int32_t> offset;
  std::vector<OldContact> entries;

  const double* find(std::int32_t owner, std::int64_t partner) const {
    if (offset.empty()) return nullptr;
    for (std::int32_t a = offset[static_cast<std::size_t>(owner)]; a < offset[static_cast<std::size_t>(owner) + 1]; ++a)
      if (entries[static_cast<std::size_t>(a)].partner == partner) return entries[static_cast<std::size_t>(a)].shear;
    return nullptr;
  }
};

struct Filed {
  std::int32_t owner;
  OldContact contact;
};

OldContacts group_by_owner(const std::vector<Filed>& filed, std::size_t n) {
  OldContacts out;
  out.offset.assign(n + 1, 0);
  for (const Filed& f : filed) ++out.offset[static_cast<std::size_t>(f.owner) + 1];
  for (std::size_t i = 0; i < n; ++i) out.offset[i + 1] += out.offset[i];
  out.entries.resize(filed.size());
  std::vector<std::int32_t> fill(out.offset.begin(), out.offset.end() - 1);
  for (const Filed& f : filed) out.entries[static_cast<std::size_t>(fill[static_cast<std::size_t>(f.owner)]++)] = f.contact;
  return out;
}

}  // namespace

void NeighbourList::build(ParticleState& state, const BumpyBase& base, double Lx, double Lz, double skin_length,
                          int threads) {
  skin = skin_length;
  const std::size_t n = state.size();
  const std::size_t nb = base.size();

  // 1. The touching contacts of the old list, by permanent id (pair histories filed under both
  //    ends, with the sign of the other end's view: Δs_ji = −Δs_ij).
  struct IdContact {
    std::int64_t owner_id;
    OldContact contact;
  };
  std::vector<IdContact> old_pairs, old_base;
  if (pair_offset.size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::int32_t a = pair_offset[i]; a < pair_offset[i + 1]; ++a) {
        const PairEntry& e = pairs[static_cast<std::size_t>(a)];
        if (!touching(e.shear)) continue;
        const std::int64_t idi = state.id[i], idj = state.id[static_cast<std::size_t>(e.j)];
        old_pairs.push_back({idi, {idj, {e.shear[0], e.shear[1], e.shear[2]}}});
        old_pairs.push_back({idj, {idi, {-e.shear[0], -e.shear[1], -e.shear[2]}}});
      }
      for (std::int32_t a = base_offset[i]; a < base_offset[i + 1]; ++a) {
        const BaseEntry& e = base_pairs[static_cast<std::size_t>(a)];
        if (touching(e.shear)) old_base.push_back({state.id[i], {e.k, {e.shear[0], e.shear[1], e.shear[2]}}});
      }
    }
  }

  // 2. Wrap x into [0, Lx).
  for (std::size_t i = 0; i < n; ++i) {
    state.x[i] -= Lx * std::floor(state.x[i] / Lx);
    if (state.x[i] >= Lx) state.x[i] -= Lx;
  }

  // 3. The cell grid: cells at least the cutoff 2 r_max + skin wide.
  double r_max = nb > 0 ? base.radius : 0.0;
  double y_lo = 0.0, y_hi = 0.0;
  bool first = true;
  auto extend = [&](double y) {
    if (first) y_lo = y_hi = y, first = false;
    y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  };
  for (std::size_t i = 0; i < n; ++i) r_max = std::max(r_max, state.radius[i]), extend(state.y[i]);
  for (std::size_t k = 0; k < nb; ++k) extend(base.y[k]);
  const double cutoff = 2.0 * r_max + skin;
  const int nx = static_cast<int>(Lx / cutoff);
  if (nx < 3)
    throw Error("channel length " + std::to_string(Lx) + " is below three neighbour cells (" +
                std::to_string(3.0 * cutoff) + ")");
  const double span_y = y_hi - y_lo + 1e-9;
  const int ny = std::max(1, static_cast<int>(span_y / cutoff));
  const int nz = std::max(1, static_cast<int>(Lz / cutoff));
  const double inv_cx = nx / Lx, inv_cy = ny / span_y, inv_cz = nz / Lz;
  const int ncell = nx * ny * nz;
  auto cell_index = [&](double x, double y, double z) {
    const int ix = std::clamp(static_cast<int>(x * inv_cx), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>((y - y_lo) * inv_cy), 0, ny - 1);
    const int iz = std::clamp(static_cast<int>((z + 0.5 * Lz) * inv_cz), 0, nz - 1);
    return (iy * nz + iz) * nx + ix;
  };

  // 4. Counting sort into cell order (stable, so the order is deterministic) and permute.
  cell_of_.resize(n);
  cell_start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = cell_index(state.x[i], state.y[i], state.z[i]);
    ++cell_start_[static_cast<std::size_t>(cell_of_[i]) + 1];
  }
  for (int c = 0; c < ncell; ++c) cell_start_[static_cast<std::size_t>(c) + 1] += cell_start_[static_cast<std::size_t>(c)];
  {
    std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      order_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_[i])]++)] = static_cast<std::int32_t>(i);
  }
  state.permute(order_);

  // 5. id → new index; then the old contacts filed by their owner's new index.
  index_of_id_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t id = state.id[i];
    if (id < 0 || static_cast<std::size_t>(id) >= n || index_of_id_[static_cast<std::size_t>(id)] >= 0)
      throw Error("neighbour list: particle ids must be 0 … N−1, each once", ErrorKind::internal);
    index_of_id_[static_cast<std::size_t>(id)] = static_cast<std::int32_t>(i);
  }
  std::vector<Filed> filed;
  filed.reserve(old_pairs.size());
  for (const IdContact& c : old_pairs) filed.push_back({index_of_id_[static_cast<std::size_t>(c.owner_id)], c.contact});
  const OldContacts old_pair_contacts = group_by_owner(filed, n);
  filed.clear();
  for (const IdContact& c : old_base) filed.push_back({index_of_id_[static_cast<std::size_t>(c.owner_id)], c.contact});
  const OldContacts old_base_contacts = group_by_owner(filed, n);

  // 6. Pairs: the own cell (j > i) and the 13 forward neighbour cells (the half stencil; cells
  //    ordered y slowest, then z, then x).
  pairs.clear();
  pair_offset.assign(n + 1, 0);
  auto add_pair = [&](std::size_t i, std::int32_t j, int image) {
    const double dx = state.x[i] - state.x[static_cast<std::size_t>(j)] - image * Lx;
    const double dy = state.y[i] - state.y[static_cast<std::size_t>(j)];
    const double dz = state.z[i] - state.z[static_cast<std::size_t>(j)];
    const double cut = state.radius[i] + state.radius[static_cast<std::size_t>(j)] + skin;
    if (dx * dx + dy * dy + dz * dz >= cut * cut) return;
    const double mi = state.mass[i], mj = state.mass[static_cast<std::size_t>(j)];
    PairEntry e{j, image, std::sqrt(mi * mj / (mi + mj)), {0.0, 0.0, 0.0}};
    if (const double* s = old_pair_contacts.find(static_cast<std::int32_t>(i), state.id[static_cast<std::size_t>(j)]))
      e.shear[0] = s[0], e.shear[1] = s[1], e.shear[2] = s[2];
    pairs.push_back(e);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const int c = cell_index(state.x[i], state.y[i], state.z[i]);
    const int ix = c % nx, iz = (c / nx) % nz, iy = c / (nx * nz);
    for (std::int32_t j = static_cast<std::int32_t>(i) + 1; j < cell_start_[static_cast<std::size_t>(c) + 1]; ++j)
      add_pair(i, j, 0);
    for (int dy = 0; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dy == 0 && (dz < 0 || (dz == 0 && dx <= 0))) continue;  // not forward
          const int jy = iy + dy, jz = iz + dz;
          if (jy >= ny || jz < 0 || jz >= nz) continue;
          int jx = ix + dx, image = 0;
          if (jx < 0) jx += nx, image = -1;
          if (jx >= nx) jx -= nx, image = 1;
          const int o = (jy * nz + jz) * nx + jx;
          for (std::int32_t j = cell_start_[static_cast<std::size_t>(o)]; j < cell_start_[static_cast<std::size_t>(o) + 1]; ++j)
            add_pair(i, j, image);
        }
    pair_offset[i + 1] = static_cast<std::int32_t>(pairs.size());
  }

  // 7. Base spheres near each particle: the full 27-cell stencil over the base's own cells.
  base_pairs.clear();
  base_offset.assign(n + 1, 0);
  if (nb > 0) {
    base_cell_start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
    std::vector<int> base_cell(nb);
    double base_top = base.y[0];
    for (std::size_t k = 0; k < nb; ++k) {
      base_cell[k] = cell_index(base.x[k], base.y[k], base.z[k]);
      ++base_cell_start_[static_cast<std::size_t>(base_cell[k]) + 1];
      base_top = std::max(base_top, base.y[k]);
    }
    for (int c = 0; c < ncell; ++c)
      base_cell_start_[static_cast<std::size_t>(c) + 1] += base_cell_start_[static_cast<std::size_t>(c)];
    std::vector<std::int32_t> fill(base_cell_start_.begin(), base_cell_start_.end() - 1);
    base_sorted_.resize(nb);
    for (std::size_t k = 0; k < nb; ++k)
      base_sorted_[static_cast<std::size_t>(fill[static_cast<std::size_t>(base_cell[k])]++)] = static_cast<std::int32_t>(k);
    for (std::size_t i = 0; i < n; ++i) {
      if (state.y[i] - state.radius[i] - skin < base_top + base.radius) {
        const int c = cell_index(state.x[i], state.y[i], state.z[i]);
        const int ix = c % nx, iz = (c / nx) % nz, iy = c / (nx * nz);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz)
            for (int dx = -1; dx <= 1; ++dx) {
              const int jy = iy + dy, jz = iz + dz;
              if (jy < 0 || jy >= ny || jz < 0 || jz >= nz) continue;
              int jx = ix + dx, image = 0;
              if (jx < 0) jx += nx, image = -1;
              if (jx >= nx) jx -= nx, image = 1;
              const int o = (jy * nz + jz) * nx + jx;
              for (std::int32_t a = base_cell_start_[static_cast<std::size_t>(o)];
                   a < base_cell_start_[static_cast<std::size_t>(o) + 1]; ++a) {
                const std::int32_t k = base_sorted_[static_cast<std::size_t>(a)];
                const double ddx = state.x[i] - base.x[static_cast<std::size_t>(k)] - image * Lx;
                const double ddy = state.y[i] - base.y[static_cast<std::size_t>(k)];
                const double ddz = state.z[i] - base.z[static_cast<std::size_t>(k)];
                const double cut = state.radius[i] + base.radius + skin;
                if (ddx * ddx + ddy * ddy + ddz * ddz >= cut * cut) continue;
                BaseEntry e{k, image, {0.0, 0.0, 0.0}};
                if (const double* s = old_base_contacts.find(static_cast<std::int32_t>(i), k))
                  e.shear[0] = s[0], e.shear[1] = s[1], e.shear[2] = s[2];
                base_pairs.push_back(e);
              }
            }
      }
      base_offset[i + 1] = static_cast<std::int32_t>(base_pairs.size());
    }
  }

  // 8. The layers of cells (y slowest: layer iy is cells iy·nz·nx … (iy+1)·nz·nx − 1), and the
  //    threads' runs of them.
  layer_begin.resize(static_cast<std::size_t>(ny) + 1);
  for (int iy = 0; iy <= ny; ++iy)
    layer_begin[static_cast<std::size_t>(iy)] = cell_start_[static_cast<std::size_t>(iy) * nz * nx];
  split_work(threads);

  // 9. Reference positions for the displacement test.
  x0 = state.x;
  y0 = state.y;
  z0 = state.z;
  ++builds;
}

void NeighbourList::split_work(int threads) {
  const int t_count = std::max(1, threads);
  const std::size_t layers = layer_begin.size() - 1;
  // cumulative[L]: the work of the layers below L.
  std::vector<double> cumulative(layers + 1, 0.0);
  for (std::size_t layer = 0; layer < layers; ++layer) {
    const auto lo = static_cast<std::size_t>(layer_begin[layer]), hi = static_cast<std::size_t>(layer_begin[layer + 1]);
    double touching_pairs = 0.0;
    for (std::int32_t a = pair_offset[lo]; a < pair_offset[hi]; ++a) touching_pairs += touching(pairs[static_cast<std::size_t>(a)].shear);
    for (std::int32_t a = base_offset[lo]; a < base_offset[hi]; ++a) touching_pairs += touching(base_pairs[static_cast<std::size_t>(a)].shear);
    cumulative[layer + 1] = cumulative[layer] + static_cast<double>(hi - lo) + (pair_offset[hi] - pair_offset[lo]) +
                            kTouchingPairWork * touching_pairs + (base_offset[hi] - base_offset[lo]);
  }
  thread_layers.assign(static_cast<std::size_t>(t_count) + 1, static_cast<std::int32_t>(layers));
  thread_layers[0] = 0;
  for (int t = 1; t < t_count; ++t) {
    // The layer boundary nearest to an equal share.
    const double share = cumulative.back() * t / t_count;
    std::size_t cut = static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), share) - cumulative.begin());
    if (cut > 0 && share - cumulative[cut - 1] < cumulative[std::min(cut, layers)] - share) --cut;
    thread_layers[static_cast<std::size_t>(t)] =
        std::max(thread_layers[static_cast<std::size_t>(t) - 1], static_cast<std::int32_t>(std::min(cut, layers)));
  }
}

}  // namespace granflow::dem
