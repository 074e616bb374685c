#pragma once
// Coarse graining of DEM samples into cross-section profiles (docs/physics.md "Measurements (coarse graining)").
// Bins span the whole periodic length Lx, bin_dy in y (from the base top y = 0 up) and bin_dz in z
// (from wall to wall). Within one averaging set every sample adds to per-bin sums; at the end of
// the set the sums become fields, and the sets' fields become the mean and standard deviation of
// the profiles file.
//   φ      = Σ_samples Σ_i V_i∩bin / (S V_bin)                      (exact sphere–bin volumes)
//   v̄      = Σ w_i m_i v_i / Σ w_i m_i,  w_i = V_i∩bin / V_i         (mass-weighted)
//   σ      = −(1/(S V_bin)) [Σ w_i m_i v′_i ⊗ v′_i + Σ_c ℓ_c f_c ⊗ r_c]  (tension positive)
//            with v′ = v − v̄ and ℓ_c the fraction of contact c's branch segment inside the bin
//   u      = √(⟨|v′|²⟩/3),  P = −tr σ/3,  τ = −σ − Pδ,  |τ| = √(½ τ:τ),  μ = |τ|/P,
//            shear_stress = σxy (= ρp g sin β ∫_y^H φ dy′ with frictionless walls: positive)
//   γ̇      = ∂v̄x/∂y (central differences; forward as in the paper on request),  I = γ̇ d/√(P/ρp)
//   q6     = |⟨Ψ⟩|, q6_local = ⟨|Ψ|⟩ over samples, Ψ = the bin's mean ψ6 of particles with
//            in-layer neighbours (see q6.hpp); beside them, from the same bonds,
//   q6_psi2 = |⟨Ψ2⟩|, Ψ2 = the bin's mean ψ2_j = (1/N_bj) Σ_k exp(2iθ_jk)   (bond alignment)
//   q6_in_layer_neighbours = n_b = ⟨N_bj⟩ over all the bin's particles (none: 0 neighbours);
//   q6_3d  = ⟨q̄6_j⟩ over the bin's particles with 3D neighbours, the averaged 3D bond order
//            (crystalline_order.hpp: FCC 0.57 in any orientation, a dense liquid ≈ 0.2);
//            n(y) from centroids in fine bins.
// With the stress, the tractions the particles exert on each sidewall, from the wall contacts
// themselves, per y bin of their contact points (columns: the wall at z = −Lz/2, at z = +Lz/2):
//   τw = −Σ_c f_c,x / (S Lx Δy)   (the wall's resistance to downslope flow: positive),
//   σw = Σ_c |f_c,z| / (S Lx Δy)  (the normal stress on the wall), with f_c the force on the particle.
#include <array>
#include <complex>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "granflow/dem/measurement_frame.hpp"
#include "granflow/dem/q6.hpp"
#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::dem {

struct BinGrid {
  double length = 0.0, width = 0.0;  // Lx, Lz
  double dy = 1.0, dz = 1.0, fine_dy = 0.05;
  std::size_t ny = 0, nz = 0, n_fine = 0;

  // Bins for y in [0, height) (height rounded up to whole bins); throws if bin_dz does not divide
  // the width.
  static BinGrid make(double length, double width, double height, double bin_dy, double bin_dz, double fine_dy);
  double y_centre(std::size_t i) const { return (static_cast<double>(i) + 0.5) * dy; }
  double z_centre(std::size_t k) const { return -0.5 * width + (static_cast<double>(k) + 0.5) * dz; }
  double bin_volume() const { return length * dy * dz; }
};

// Which groups of sums a set of requested fields needs (nothing else is accumulated).
struct FieldNeeds {
  bool velocity = false, fluctuations = false, stress = false, q6 = false, fine = false;
  static FieldNeeds for_fields(const std::set<std::string>& fields);
};

// The fields of one averaging set, each [ny][nz] (fine number density [n_fine][nz]); the wall
// tractions "shear_stress" and "normal_stress" [ny][2] (empty when not measured).
struct SetFields {
  std::map<std::string, io::SectionMap> maps;
  io::SectionMap fine_number_density;
  std::map<std::string, io::SectionMap> wall;
};

struct CoarseGrainOptions {
  std::set<std::string> fields;           // requested profile fields (all of them if empty)
  InLayerNeighbourRule q6_rule;
  bool forward_shear_rate = false;        // the paper's forward difference instead of central
  double diameter = 1.0;                  // d in I = γ̇ d/√(P/ρp)
};

// Accumulates the samples of one averaging set.
class CrossSectionAccumulator {
 public:
  CrossSectionAccumulator(const BinGrid& grid, const CoarseGrainOptions& options);

  void add_sample(const MeasurementFrame& frame);
  std::size_t samples() const { return samples_; }
  // The set's fields; the accumulator can then be reset for the next set.
  SetFields finish() const;
  void reset();
  // The running sums, for checkpoints: a restored accumulator continues the set exactly (a
  // checkpoint written before the wall tractions were measured: the set goes without them).
  void save(io::Hdf5Writer& out, const std::string& group) const;
  void load(const io::Hdf5Reader& in, const std::string& group);

 private:
  std::size_t index(std::size_t i, std::size_t k) const { return i * grid_.nz + k; }
  void add_particles(const MeasurementFrame& frame);
  void add_contacts(const MeasurementFrame& frame);
  void add_order(const MeasurementFrame& frame);

  // The steps of finish(), each adding its fields of the set.
  io::SectionMap empty_map() const;  // NaN in every bin
  void finish_density_and_velocity(std::map<std::string, io::SectionMap>& f) const;
  void finish_shear_rate(std::map<std::string, io::SectionMap>& f) const;
  std::array<io::SectionMap, 6> finish_fluctuations(std::map<std::string, io::SectionMap>& f) const;
  void finish_stress(const std::array<io::SectionMap, 6>& sigma, std::map<std::string, io::SectionMap>& f) const;
  std::map<std::string, io::SectionMap> finish_wall_tractions() const;
  void finish_order(std::map<std::string, io::SectionMap>& f) const;
  io::SectionMap finish_fine_number_density() const;
  void keep_requested_fields(std::map<std::string, io::SectionMap>& f) const;

  // Calls visit(name, data, rows, columns) for every running sum (save and load).
  template <class Self, class Visit>
  static void for_each_sum(Self& a, Visit&& visit);

  BinGrid grid_;
  CoarseGrainOptions options_;
  FieldNeeds needs_;
  std::size_t samples_ = 0;
  std::vector<double> volume_, mass_;
  std::vector<Vec3> momentum_;
  std::vector<std::array<double, 6>> second_moment_;   // Σ w m v⊗v (xx, xy, xz, yy, yz, zz)
  std::vector<std::array<double, 6>> contact_;         // Σ ℓ sym(f⊗r)
  std::vector<std::array<double, 4>> wall_;            // per y bin: Σ −f_x, Σ |f_z| at z = −Lz/2, then +Lz/2
  bool wall_complete_ = true;                          // false: the set started before wall sums were kept
  std::vector<std::complex<double>> psi_sum_;          // Σ_samples Ψ
  std::vector<double> psi_abs_sum_, psi_abs2_sum_, psi_random_variance_;
  std::vector<double> psi_samples_, with_neighbours_, without_neighbours_;
  std::vector<std::complex<double>> psi2_sum_;         // Σ_samples Ψ2
  std::vector<double> neighbour_sum_;                  // Σ_samples Σ_j N_bj over the bin's particles
  bool anisotropy_complete_ = true;                    // false: the set started before Ψ2 and N_b were kept
  std::vector<double> crystal_sum_, crystal_count_;    // Σ_samples Σ_j q̄6_j, and the particles counted
  bool crystal_complete_ = true;                       // false: the set started before q̄6 was kept
  // The flag of a sum that older checkpoints lack (nullptr for the others).
  template <class Self>
  static auto* completeness_of(Self& a, const std::string& sum);
  std::vector<double> fine_counts_;
};

// A finished set's fields in a checkpoint group, and back.
void save_set(io::Hdf5Writer& out, const std::string& group, const SetFields& set);
SetFields load_set(const io::Hdf5Reader& in, const std::string& group);

// Volume flow rate of one set, Q = Σ φ vx Δy Δz over the bins holding material (vx is the
// mass-weighted bin mean, so φ vx is the bin's volume flux density); NaN without φ or vx.
double volume_flow_rate(const SetFields& set, const BinGrid& grid);

// Mean and standard deviation (over sets, n − 1) of every field into a profiles struct (the wall
// tractions when every set has them), and each set's volume flow rate; the grid, the fine bins
// and the fields are set, the scene, provenance and measurement notes are left to the caller.
io::Profiles combine_sets(const BinGrid& grid, const std::vector<SetFields>& sets);

// Fraction of the branch segment a → b (projected on y–z) inside each bin: calls
// add(bin_i, bin_k, fraction) for every bin the segment crosses.
template <class Add>
void split_segment_over_bins(const BinGrid& grid, double ya, double za, double yb, double zb, Add&& add);

}  // namespace granflow::dem

#include "granflow/dem/detail/split_segment.hpp"
