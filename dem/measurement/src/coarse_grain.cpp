#include "granflow/dem/coarse_grain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "granflow/dem/crystalline_order.hpp"
#include "granflow/dem/sphere_bin_volume.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/profile_fields.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// Symmetric tensor components in the order xx, xy, xz, yy, yz, zz.
constexpr const char* kStressNames[6] = {"stress_xx", "stress_xy", "stress_xz", "stress_yy", "stress_yz", "stress_zz"};

std::array<double, 6> symmetric_outer(const Vec3& a, const Vec3& b) {
  return {a.x * b.x, 0.5 * (a.x * b.y + a.y * b.x), 0.5 * (a.x * b.z + a.z * b.x),
          a.y * b.y, 0.5 * (a.y * b.z + a.z * b.y), a.z * b.z};
}

}  // namespace

BinGrid BinGrid::make(double length, double width, double height, double bin_dy, double bin_dz, double fine_dy) {
  if (bin_dy < 0.1 || bin_dz < 0.1)
    throw Error("measure.bin_dy and bin_dz must be at least 0.1 d (got " + std::to_string(bin_dy) + ", " +
                std::to_string(bin_dz) + ")");
  double columns = width / bin_dz;
  if (std::abs(columns - std::round(columns)) > 1e-9 * columns)
    throw Error("measure.bin_dz = " + std::to_string(bin_dz) + " does not divide channel.width = " + std::to_string(width));
  BinGrid g;
  g.length = length;
  g.width = width;
  g.dy = bin_dy;
  g.dz = bin_dz;
  g.fine_dy = fine_dy;
  g.nz = static_cast<std::size_t>(std::round(columns));
  g.ny = static_cast<std::size_t>(std::ceil(height / bin_dy));
  g.n_fine = static_cast<std::size_t>(std::ceil(double(g.ny) * bin_dy / fine_dy));
  return g;
}

FieldNeeds FieldNeeds::for_fields(const std::set<std::string>& fields) {
  auto any = [&](std::initializer_list<const char*> names) {
    for (const char* n : names)
      if (fields.count(n)) return true;
    return false;
  };
  FieldNeeds needs;
  needs.stress = any({"pressure", "shear_stress", "mu", "inertial_number", "stress_xx", "stress_xy", "stress_xz",
                      "stress_yy", "stress_yz", "stress_zz"});
  needs.fluctuations = needs.stress || any({"u_rms"});
  needs.velocity = needs.fluctuations || any({"vx", "vy", "vz", "shear_rate", "phi"});
  needs.q6 = any({"q6", "q6_local"});
  needs.fine = any({"number_density"});
  return needs;
}

CrossSectionAccumulator::CrossSectionAccumulator(const BinGrid& grid, const CoarseGrainOptions& options)
    : grid_(grid), options_(options) {
  if (options_.fields.empty()) {
    const auto& all = io::profile_field_names();
    options_.fields.insert(all.begin(), all.end());
  }
  needs_ = FieldNeeds::for_fields(options_.fields);
  reset();
}

void CrossSectionAccumulator::reset() {
  const std::size_t n = grid_.ny * grid_.nz;
  samples_ = 0;
  volume_.assign(n, 0.0);
  mass_.assign(n, 0.0);
  momentum_.assign(n, Vec3{});
  second_moment_.assign(needs_.fluctuations ? n : 0, {});
  contact_.assign(needs_.stress ? n : 0, {});
  wall_.assign(needs_.stress ? grid_.ny : 0, {});
  wall_complete_ = true;
  const std::size_t nq = needs_.q6 ? n : 0;
  psi_sum_.assign(nq, 0.0);
  psi_abs_sum_.assign(nq, 0.0);
  psi_abs2_sum_.assign(nq, 0.0);
  psi_random_variance_.assign(nq, 0.0);
  psi_samples_.assign(nq, 0.0);
  with_neighbours_.assign(nq, 0.0);
  without_neighbours_.assign(nq, 0.0);
  psi2_sum_.assign(nq, 0.0);
  neighbour_sum_.assign(nq, 0.0);
  anisotropy_complete_ = true;
  crystal_sum_.assign(nq, 0.0);
  crystal_count_.assign(nq, 0.0);
  crystal_complete_ = true;
  fine_counts_.assign(needs_.fine ? grid_.n_fine * grid_.nz : 0, 0.0);
}

void CrossSectionAccumulator::add_sample(const MeasurementFrame& frame) {
  add_particles(frame);
  if (needs_.stress) add_contacts(frame);
  if (needs_.q6) add_order(frame);
  ++samples_;
}

void CrossSectionAccumulator::add_particles(const MeasurementFrame& frame) {
  const double z_low = -0.5 * grid_.width;
  for (std::size_t p = 0; p < frame.size(); ++p) {
    const Vec3& x = frame.position[p];
    const Vec3& v = frame.velocity[p];
    const double R = 0.5 * frame.diameter[p];
    const double particle_volume = kPi * frame.diameter[p] * frame.diameter[p] * frame.diameter[p] / 6.0;
    if (needs_.fine) {
      double fi = std::floor(x.y / grid_.fine_dy), fk = std::floor((x.z - z_low) / grid_.dz);
      if (fi >= 0 && fk >= 0 && fi < double(grid_.n_fine) && fk < double(grid_.nz))
        fine_counts_[std::size_t(fi) * grid_.nz + std::size_t(fk)] += 1.0;
    }
    // Every bin the sphere overlaps gets its exact share of the sphere's volume.
    long i0 = long(std::floor((x.y - R) / grid_.dy)), i1 = long(std::floor((x.y + R) / grid_.dy));
    long k0 = long(std::floor((x.z - R - z_low) / grid_.dz)), k1 = long(std::floor((x.z + R - z_low) / grid_.dz));
    for (long i = std::max(i0, 0L); i <= std::min(i1, long(grid_.ny) - 1); ++i) {
      for (long k = std::max(k0, 0L); k <= std::min(k1, long(grid_.nz) - 1); ++k) {
        double y0 = double(i) * grid_.dy, z0 = z_low + double(k) * grid_.dz;
        double part = sphere_bin_volume(R, x.y, x.z, y0, y0 + grid_.dy, z0, z0 + grid_.dz);
        if (part <= 0.0) continue;
        std::size_t b = index(std::size_t(i), std::size_t(k));
        double wm = frame.mass[p] * part / particle_volume;  // w_i m_i
        volume_[b] += part;
        mass_[b] += wm;
        momentum_[b].x += wm * v.x;
        momentum_[b].y += wm * v.y;
        momentum_[b].z += wm * v.z;
        if (needs_.fluctuations) {
          auto vv = symmetric_outer(v, v);
          for (int c = 0; c < 6; ++c) second_moment_[b][c] += wm * vv[c];
        }
      }
    }
  }
}

void CrossSectionAccumulator::add_contacts(const MeasurementFrame& frame) {
  for (const ContactRecord& c : frame.contacts) {
    if (c.wall) {  // the traction on the wall, in the y bin of the contact point
      const double y = c.centre.y - c.branch.y, z = c.centre.z - c.branch.z;
      const double i = std::floor(y / grid_.dy);
      if (i >= 0.0 && i < double(grid_.ny)) {
        std::array<double, 4>& w = wall_[std::size_t(i)];
        const int side = z < 0.0 ? 0 : 2;
        w[side] -= c.force.x;
        w[side + 1] += std::abs(c.force.z);
      }
    }
    auto fr = symmetric_outer(c.force, c.branch);
    double ya = c.centre.y - c.branch.y, za = c.centre.z - c.branch.z;
    split_segment_over_bins(grid_, ya, za, c.centre.y, c.centre.z, [&](std::size_t i, std::size_t k, double fraction) {
      auto& sum = contact_[index(i, k)];
      for (int m = 0; m < 6; ++m) sum[m] += fraction * fr[m];
    });
  }
}

void CrossSectionAccumulator::add_order(const MeasurementFrame& frame) {
  const std::size_t n = grid_.ny * grid_.nz, none = n;
  const double z_low = -0.5 * grid_.width;
  std::vector<std::size_t> bin(frame.size(), none);
  for (std::size_t p = 0; p < frame.size(); ++p) {
    double fi = std::floor(frame.position[p].y / grid_.dy), fk = std::floor((frame.position[p].z - z_low) / grid_.dz);
    if (fi >= 0 && fk >= 0 && fi < double(grid_.ny) && fk < double(grid_.nz)) bin[p] = index(std::size_t(fi), std::size_t(fk));
  }
  // ψ_j = (1/N_j) Σ_k e_jk, and the bin mean Ψ = (1/n) Σ_j ψ_j over its n particles with bonds.
  std::vector<InLayerBond> bonds = in_layer_bonds(frame, options_.q6_rule);
  std::vector<std::complex<double>> psi(frame.size());
  // The same for the bond anisotropy: ψ2_j = (1/N_j) Σ_k exp(2iθ_jk), Ψ2 = (1/n) Σ_j ψ2_j.
  std::vector<std::complex<double>> psi2(frame.size());
  std::vector<double> bonds_of(frame.size(), 0.0);
  for (const InLayerBond& b : bonds) {
    psi[b.j] += b.e, psi[b.k] += b.e;
    psi2[b.j] += b.e2, psi2[b.k] += b.e2;
    bonds_of[b.j] += 1.0, bonds_of[b.k] += 1.0;
  }
  std::vector<std::complex<double>> psi_bin(n), psi2_bin(n);
  std::vector<double> with(n, 0.0), without(n, 0.0), random_bond_variance(n, 0.0);
  for (std::size_t p = 0; p < frame.size(); ++p) {
    if (bin[p] == none) continue;
    neighbour_sum_[bin[p]] += bonds_of[p];  // N_b counts every particle of the bin, 0 included
    if (bonds_of[p] == 0.0) {
      without[bin[p]] += 1.0;
      continue;
    }
    psi_bin[bin[p]] += psi[p] / bonds_of[p];
    psi2_bin[bin[p]] += psi2[p] / bonds_of[p];
    with[bin[p]] += 1.0;
  }
  // The noise floor of q6_local: if every bond had a random orientation, bond b = (j, k) would add
  // e_b c_b to nΨ with c_b = [j in bin]/N_j + [k in bin]/N_k (one bond feeds both ends, so the
  // ψ of neighbours are correlated), and E|Ψ|² = Σ_b c_b² / n².
  for (const InLayerBond& b : bonds) {
    double cj = 1.0 / bonds_of[b.j], ck = 1.0 / bonds_of[b.k];
    if (bin[b.j] != none && bin[b.j] == bin[b.k]) {
      random_bond_variance[bin[b.j]] += (cj + ck) * (cj + ck);
    } else {
      if (bin[b.j] != none) random_bond_variance[bin[b.j]] += cj * cj;
      if (bin[b.k] != none) random_bond_variance[bin[b.k]] += ck * ck;
    }
  }
  // q6_3d: the bin's sum of q̄6_j over its particles with 3D neighbours.
  const std::vector<std::optional<double>> q6_3d = averaged_bond_order_q6(frame, kCrystallineCutoff * options_.diameter);
  for (std::size_t p = 0; p < frame.size(); ++p)
    if (bin[p] != none && q6_3d[p]) crystal_sum_[bin[p]] += *q6_3d[p], crystal_count_[bin[p]] += 1.0;
  for (std::size_t b = 0; b < n; ++b) {
    with_neighbours_[b] += with[b];
    without_neighbours_[b] += without[b];
    if (with[b] == 0.0) continue;
    std::complex<double> Psi = psi_bin[b] / with[b];  // Ψ = the bin's mean ψ of this sample
    psi_sum_[b] += Psi;
    psi2_sum_[b] += psi2_bin[b] / with[b];  // Ψ2 of this sample
    psi_abs_sum_[b] += std::abs(Psi);
    psi_abs2_sum_[b] += std::norm(Psi);
    psi_random_variance_[b] += random_bond_variance[b] / (with[b] * with[b]);
    psi_samples_[b] += 1.0;
  }
}

SetFields CrossSectionAccumulator::finish() const {
  if (samples_ == 0) throw Error("coarse graining: an averaging set has no samples", ErrorKind::internal);
  SetFields out;
  finish_density_and_velocity(out.maps);  // φ and the mass-averaged velocity
  finish_shear_rate(out.maps);            // ∂v̄x/∂y along each z column
  if (needs_.fluctuations) {
    const std::array<io::SectionMap, 6> sigma = finish_fluctuations(out.maps);  // u_rms and σ
    if (needs_.stress) {
      finish_stress(sigma, out.maps);  // σ, P, |τ|, μ, I
      if (wall_complete_) out.wall = finish_wall_tractions();
    }
  }
  if (needs_.q6) finish_order(out.maps);                              // q6 estimators and their floors
  if (needs_.fine) out.fine_number_density = finish_fine_number_density();
  keep_requested_fields(out.maps);
  return out;
}

io::SectionMap CrossSectionAccumulator::empty_map() const {
  return io::SectionMap(io::SectionMap::Constant(grid_.ny, grid_.nz, kNaN));
}

// φ = Σ V_in / (S V_bin), v̄ = Σ m v / Σ m in each bin.
void CrossSectionAccumulator::finish_density_and_velocity(std::map<std::string, io::SectionMap>& f) const {
  const std::size_t ny = grid_.ny, nz = grid_.nz;
  const double S = double(samples_), V = grid_.bin_volume();
  io::SectionMap phi = empty_map(), vx = empty_map(), vy = empty_map(), vz = empty_map();
  for (std::size_t i = 0; i < ny; ++i) {
    for (std::size_t k = 0; k < nz; ++k) {
      std::size_t b = index(i, k);
      phi(i, k) = volume_[b] / (S * V);
      if (mass_[b] > 0.0) {
        vx(i, k) = momentum_[b].x / mass_[b];
        vy(i, k) = momentum_[b].y / mass_[b];
        vz(i, k) = momentum_[b].z / mass_[b];
      }
    }
  }
  f["phi"] = phi;
  f["vx"] = vx;
  f["vy"] = vy;
  f["vz"] = vz;
}

// Shear rate ∂v̄x/∂y along each z column: central differences inside, one-sided at the ends
// (or the paper's forward difference everywhere but the top bin).
void CrossSectionAccumulator::finish_shear_rate(std::map<std::string, io::SectionMap>& f) const {
  const std::size_t ny = grid_.ny, nz = grid_.nz;
  const io::SectionMap& vx = f.at("vx");
  io::SectionMap shear_rate = empty_map();
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t i = 0; i < ny; ++i) {
      if (ny < 2) continue;
      std::size_t lo, hi;
      if (options_.forward_shear_rate) {
        lo = i + 1 < ny ? i : i - 1;
        hi = lo + 1;
      } else {
        lo = i > 0 ? i - 1 : i;
        hi = i + 1 < ny ? i + 1 : i;
      }
      shear_rate(i, k) = (vx(hi, k) - vx(lo, k)) / (double(hi - lo) * grid_.dy);
    }
  }
  f["shear_rate"] = shear_rate;
}

// u_rms = √(tr Σ w m v′⊗v′ / 3M) and σ = −(streaming + contact) / (S V) (the contact part with a
// stress field only).
std::array<io::SectionMap, 6> CrossSectionAccumulator::finish_fluctuations(std::map<std::string, io::SectionMap>& f) const {
  const std::size_t ny = grid_.ny, nz = grid_.nz;
  const double S = double(samples_), V = grid_.bin_volume();
  const io::SectionMap &vx = f.at("vx"), &vy = f.at("vy"), &vz = f.at("vz");
  io::SectionMap u = empty_map();
  std::array<io::SectionMap, 6> sigma;
  for (auto& s : sigma) s = empty_map();
  for (std::size_t i = 0; i < ny; ++i) {
    for (std::size_t k = 0; k < nz; ++k) {
      std::size_t b = index(i, k);
      if (mass_[b] <= 0.0) continue;
      Vec3 mean{vx(i, k), vy(i, k), vz(i, k)};
      auto mm = symmetric_outer(mean, mean);
      std::array<double, 6> streaming;  // Σ w m v′⊗v′ = Σ w m v⊗v − M v̄⊗v̄
      for (int c = 0; c < 6; ++c) streaming[c] = second_moment_[b][c] - mass_[b] * mm[c];
      u(i, k) = std::sqrt(std::max(streaming[0] + streaming[3] + streaming[5], 0.0) / (3.0 * mass_[b]));
      for (int c = 0; c < 6; ++c) {
        double contact = needs_.stress ? contact_[b][c] : 0.0;
        sigma[c](i, k) = -(streaming[c] + contact) / (S * V);
      }
    }
  }
  f["u_rms"] = u;
  return sigma;
}

// P = −tr σ / 3, |τ| = √(½ τ:τ) with τ = −σ − Pδ, μ = |τ| / P, I = |γ̇| d / √(P/ρp), and σ itself.
void CrossSectionAccumulator::finish_stress(const std::array<io::SectionMap, 6>& sigma,
                                            std::map<std::string, io::SectionMap>& f) const {
  const std::size_t ny = grid_.ny, nz = grid_.nz;
  const io::SectionMap& shear_rate = f.at("shear_rate");
  io::SectionMap P = empty_map(), tau_abs = empty_map(), mu = empty_map(), shear_stress = empty_map(), I = empty_map();
  for (std::size_t i = 0; i < ny; ++i) {
    for (std::size_t k = 0; k < nz; ++k) {
      double sxx = sigma[0](i, k), sxy = sigma[1](i, k), sxz = sigma[2](i, k);
      double syy = sigma[3](i, k), syz = sigma[4](i, k), szz = sigma[5](i, k);
      double p = -(sxx + syy + szz) / 3.0;
      // τ = −σ − Pδ; |τ| = √(½ τ:τ)
      double txx = -sxx - p, tyy = -syy - p, tzz = -szz - p;
      double tt = txx * txx + tyy * tyy + tzz * tzz + 2.0 * (sxy * sxy + sxz * sxz + syz * syz);
      P(i, k) = p;
      tau_abs(i, k) = std::sqrt(0.5 * tt);
      shear_stress(i, k) = sxy;  // σxy: carried across a y-plane, positive for downslope flow
      if (p > 0.0) {
        mu(i, k) = tau_abs(i, k) / p;
        I(i, k) = std::abs(shear_rate(i, k)) * options_.diameter / std::sqrt(p / io::kParticleDensity);
      }
    }
  }
  f["pressure"] = P;
  f["shear_stress"] = shear_stress;
  f["mu"] = mu;
  f["inertial_number"] = I;
  for (int c = 0; c < 6; ++c) f[kStressNames[c]] = sigma[c];
}

// The sidewalls' tractions per y bin: the wall forces over S samples of the wall strip Lx Δy.
std::map<std::string, io::SectionMap> CrossSectionAccumulator::finish_wall_tractions() const {
  const std::size_t ny = grid_.ny;
  const double S = double(samples_);
  io::SectionMap shear(ny, 2), normal(ny, 2);
  const double area = S * grid_.length * grid_.dy;  // S samples of the wall strip Lx Δy
  for (std::size_t i = 0; i < ny; ++i)
    for (int side = 0; side < 2; ++side) {
      shear(i, side) = wall_[i][2 * side] / area;
      normal(i, side) = wall_[i][2 * side + 1] / area;
    }
  return {{"shear_stress", shear}, {"normal_stress", normal}};
}

// The coherent q6 = |ΣΨ| / S and local q6 = Σ|Ψ| / S, the fraction left out for want of in-layer
// neighbours, and each estimator's random-phase floor; beside them the bond anisotropy
// ψ2 = |ΣΨ2| / S and the mean number of in-layer neighbours n_b = Σ N_bj / (particles counted).
void CrossSectionAccumulator::finish_order(std::map<std::string, io::SectionMap>& f) const {
  const std::size_t ny = grid_.ny, nz = grid_.nz;
  io::SectionMap q6 = empty_map(), q6_local = empty_map(), excluded = empty_map(), floor_q6 = empty_map(),
                 floor_local = empty_map(), psi2 = empty_map(), neighbours = empty_map(), q6_3d = empty_map();
  for (std::size_t i = 0; i < ny; ++i) {
    for (std::size_t k = 0; k < nz; ++k) {
      std::size_t b = index(i, k);
      double counted = with_neighbours_[b] + without_neighbours_[b];
      if (counted > 0.0) excluded(i, k) = without_neighbours_[b] / counted;
      if (counted > 0.0 && anisotropy_complete_) neighbours(i, k) = neighbour_sum_[b] / counted;
      if (crystal_count_[b] > 0.0 && crystal_complete_) q6_3d(i, k) = crystal_sum_[b] / crystal_count_[b];
      double Sq = psi_samples_[b];
      if (Sq == 0.0) continue;
      q6(i, k) = std::abs(psi_sum_[b] / Sq);
      q6_local(i, k) = psi_abs_sum_[b] / Sq;
      if (anisotropy_complete_) psi2(i, k) = std::abs(psi2_sum_[b] / Sq);
      // Random-phase floors: the mean modulus of a sum of many independent random phasors with
      // E|Z|² = σ² is √(πσ²/4) (Rayleigh). For q6_local σ² is the random-bond variance of Ψ
      // (add_order); for the coherent q6, σ² = ⟨|Ψ|²⟩/S over the set's S samples.
      floor_local(i, k) = std::sqrt(0.25 * kPi * psi_random_variance_[b] / Sq);
      floor_q6(i, k) = std::sqrt(0.25 * kPi * (psi_abs2_sum_[b] / Sq) / Sq);
    }
  }
  f["q6"] = q6;
  f["q6_local"] = q6_local;
  f["q6_excluded_fraction"] = excluded;
  f["q6_noise_floor"] = floor_q6;
  f["q6_local_noise_floor"] = floor_local;
  f["q6_psi2"] = psi2;
  f["q6_in_layer_neighbours"] = neighbours;
  f["q6_3d"] = q6_3d;
}

// Particles per unit volume in the fine y bins.
io::SectionMap CrossSectionAccumulator::finish_fine_number_density() const {
  const std::size_t nz = grid_.nz;
  const double S = double(samples_);
  io::SectionMap n(grid_.n_fine, nz);
  for (std::size_t i = 0; i < grid_.n_fine; ++i)
    for (std::size_t k = 0; k < nz; ++k)
      n(i, k) = fine_counts_[i * nz + k] / (S * grid_.length * grid_.fine_dy * grid_.dz);
  return n;
}

// Keeps the requested fields and the diagnostics of the requested q6 estimators only.
void CrossSectionAccumulator::keep_requested_fields(std::map<std::string, io::SectionMap>& f) const {
  for (auto it = f.begin(); it != f.end();) {
    bool diagnostic = it->first.rfind("q6_", 0) == 0 && needs_.q6;
    it = (options_.fields.count(it->first) || diagnostic) ? std::next(it) : f.erase(it);
  }
}

// The accumulator's sums as flat arrays by name (vectors of structs flattened row by row).
template <class Self, class Visit>
void CrossSectionAccumulator::for_each_sum(Self& a, Visit&& visit) {
  // Vec3, std::array<double, 6> and std::complex<double> are arrays of doubles in memory.
  using Double = std::conditional_t<std::is_const_v<Self>, const double, double>;
  auto flat = [](auto& v) { return reinterpret_cast<Double*>(v.data()); };
  visit("volume", a.volume_.data(), a.volume_.size(), 1);
  visit("mass", a.mass_.data(), a.mass_.size(), 1);
  visit("momentum", flat(a.momentum_), a.momentum_.size(), 3);
  visit("second_moment", flat(a.second_moment_), a.second_moment_.size(), 6);
  visit("contact", flat(a.contact_), a.contact_.size(), 6);
  visit("wall_traction", flat(a.wall_), a.wall_.size(), 4);
  visit("psi_sum", flat(a.psi_sum_), a.psi_sum_.size(), 2);
  visit("psi_abs_sum", a.psi_abs_sum_.data(), a.psi_abs_sum_.size(), 1);
  visit("psi_abs2_sum", a.psi_abs2_sum_.data(), a.psi_abs2_sum_.size(), 1);
  visit("psi_random_variance", a.psi_random_variance_.data(), a.psi_random_variance_.size(), 1);
  visit("psi_samples", a.psi_samples_.data(), a.psi_samples_.size(), 1);
  visit("with_neighbours", a.with_neighbours_.data(), a.with_neighbours_.size(), 1);
  visit("without_neighbours", a.without_neighbours_.data(), a.without_neighbours_.size(), 1);
  visit("psi2_sum", flat(a.psi2_sum_), a.psi2_sum_.size(), 2);
  visit("neighbour_sum", a.neighbour_sum_.data(), a.neighbour_sum_.size(), 1);
  visit("crystal_sum", a.crystal_sum_.data(), a.crystal_sum_.size(), 1);
  visit("crystal_count", a.crystal_count_.data(), a.crystal_count_.size(), 1);
  visit("fine_counts", a.fine_counts_.data(), a.fine_counts_.size(), 1);
}

template <class Self>
auto* CrossSectionAccumulator::completeness_of(Self& a, const std::string& sum) {
  using Flag = std::conditional_t<std::is_const_v<Self>, const bool, bool>;
  if (sum == "wall_traction") return static_cast<Flag*>(&a.wall_complete_);
  if (sum == "psi2_sum" || sum == "neighbour_sum") return static_cast<Flag*>(&a.anisotropy_complete_);
  if (sum == "crystal_sum" || sum == "crystal_count") return static_cast<Flag*>(&a.crystal_complete_);
  return static_cast<Flag*>(nullptr);
}

void CrossSectionAccumulator::save(io::Hdf5Writer& out, const std::string& group) const {
  out.attribute(group, "samples", static_cast<std::int64_t>(samples_));
  for_each_sum(*this, [&](const char* name, const double* data, std::size_t rows, std::size_t cols) {
    // A set resumed from a checkpoint without some sums has only part of them: none are written,
    // so that a later resume knows it too.
    const bool* complete = completeness_of(*this, name);
    if (complete && !*complete) return;
    out.write(group + "/" + name, std::vector<double>(data, data + rows * cols), cols);
  });
}

void CrossSectionAccumulator::load(const io::Hdf5Reader& in, const std::string& group) {
  reset();
  samples_ = static_cast<std::size_t>(in.read_integer(group, "samples"));
  for_each_sum(*this, [&](const char* name, double* data, std::size_t rows, std::size_t cols) {
    bool* complete = completeness_of(*this, name);
    if (complete && !in.has(group + "/" + name)) {
      // A checkpoint from before these sums were kept (the wall tractions, Ψ2 and N_b, q̄6): a set
      // it had begun writes them as NaN (the wall tractions not at all), one that had not begun
      // starts them with its first sample.
      *complete = *complete && (rows == 0 || samples_ == 0);
      return;
    }
    std::vector<double> values = in.read_doubles(group + "/" + name);
    if (values.size() != rows * cols)
      throw Error(in.path() + ": " + group + "/" + name + " does not match the bin grid of the run");
    std::copy(values.begin(), values.end(), data);
  });
}

void save_set(io::Hdf5Writer& out, const std::string& group, const SetFields& set) {
  for (const auto& [name, map] : set.maps) out.write(group + "/" + name, map);
  out.write(group + "/fine/number_density", set.fine_number_density);
  for (const auto& [name, map] : set.wall) out.write(group + "/wall/" + name, map);
}

SetFields load_set(const io::Hdf5Reader& in, const std::string& group) {
  SetFields set;
  for (const std::string& name : in.members(group))
    if (name != "fine" && name != "wall") set.maps[name] = in.read_map(group + "/" + name);
  set.fine_number_density = in.read_map(group + "/fine/number_density");
  if (in.has(group + "/wall"))
    for (const std::string& name : in.members(group + "/wall")) set.wall[name] = in.read_map(group + "/wall/" + name);
  return set;
}

double volume_flow_rate(const SetFields& set, const BinGrid& grid) {
  if (!set.maps.count("vx") || !set.maps.count("phi")) return kNaN;
  const io::SectionMap& phi = set.maps.at("phi");
  const io::SectionMap& vx = set.maps.at("vx");
  double q = 0.0;
  for (Eigen::Index i = 0; i < phi.rows(); ++i)
    for (Eigen::Index k = 0; k < phi.cols(); ++k)
      if (std::isfinite(vx(i, k)) && std::isfinite(phi(i, k))) q += phi(i, k) * vx(i, k);
  return q * grid.dy * grid.dz;
}

io::Profiles combine_sets(const BinGrid& grid, const std::vector<SetFields>& sets) {
  if (sets.empty()) throw Error("coarse graining: no averaging sets", ErrorKind::internal);
  io::Profiles p;
  p.y.resize(long(grid.ny));
  p.z.resize(long(grid.nz));
  for (std::size_t i = 0; i < grid.ny; ++i) p.y[long(i)] = grid.y_centre(i);
  for (std::size_t k = 0; k < grid.nz; ++k) p.z[long(k)] = grid.z_centre(k);
  p.fine_y.resize(long(grid.n_fine));
  for (std::size_t i = 0; i < grid.n_fine; ++i) p.fine_y[long(i)] = (double(i) + 0.5) * grid.fine_dy;
  const double n = double(sets.size());
  auto mean_and_std = [&](auto get, io::SectionMap& mean, io::SectionMap& std) {
    mean = io::SectionMap::Zero(get(sets[0]).rows(), get(sets[0]).cols());
    for (const auto& s : sets) mean += get(s);
    mean /= n;
    std = io::SectionMap::Zero(mean.rows(), mean.cols());
    if (sets.size() > 1) {
      for (const auto& s : sets) std += (get(s) - mean).cwiseAbs2();
      std = (std / (n - 1.0)).cwiseSqrt();
    }
  };
  for (const auto& [name, first] : sets[0].maps) {
    mean_and_std([&](const SetFields& s) -> const io::SectionMap& { return s.maps.at(name); }, p.mean[name], p.std[name]);
  }
  if (sets[0].fine_number_density.size() > 0) {
    io::SectionMap std;
    mean_and_std([](const SetFields& s) -> const io::SectionMap& { return s.fine_number_density; },
                 p.fine_number_density, std);
  } else {
    p.fine_number_density = io::SectionMap::Zero(long(grid.n_fine), long(grid.nz));
  }
  const bool walls = std::all_of(sets.begin(), sets.end(), [](const SetFields& s) { return !s.wall.empty(); });
  if (walls)
    for (const auto& [name, first] : sets[0].wall)
      mean_and_std([&](const SetFields& s) -> const io::SectionMap& { return s.wall.at(name); }, p.wall_mean[name],
                   p.wall_std[name]);
  p.set_flow_rate.resize(Eigen::Index(sets.size()));
  for (std::size_t k = 0; k < sets.size(); ++k) p.set_flow_rate[Eigen::Index(k)] = volume_flow_rate(sets[k], grid);
  if (!p.set_flow_rate.allFinite()) p.set_flow_rate.resize(0);
  p.measurement["sets"] = n;
  p.measurement["bin_dy"] = grid.dy;
  p.measurement["bin_dz"] = grid.dz;
  return p;
}

}  // namespace granflow::dem
