#pragma once
// The discretised downslope momentum balance on the cross-section (docs/physics.md "The continuum model", docs/numerics.md "Finite volumes on the cross-section grid"):
//
//   ρp φ ∂u/∂t = ∂y(η ∂y u) + ∂z(η ∂z u) + ρp φ g sin β,   η = μ(I, q6) P / |γ̇|,  |γ̇| = |∇u|,
//
// cell-centred finite volumes. The flux through a face is τ_f = μ(I_f) P_f g_n / |γ̇|_ε with the
// normal gradient g_n two-point across the face and |γ̇|_ε = √(g_n² + g_t² + ε²), g_t the tangential
// gradient averaged from the two cells' centred gradients. One face value serves both cells with
// opposite signs (conservative), and for a frozen viscosity the operator is the symmetric two-point
// Laplacian. ε regularises the yield (|γ̇| → 0, fixed bed): below yield the material creeps at a
// rate O(ε). Boundaries: base y = 0 no slip (u = 0 on the face), surface y = H stress free; the
// sidewalls are Coulomb (wall stress μw P s_δ(u) against the motion, s_δ(u) = u/√(u² + δ²), the
// regularised sign(u), with the cell-centre velocity as the slip), no slip, frictionless, or a
// symmetry plane (zero flux) when half the width is solved.
//
// With a nonlocal excess fluidity Δ = g − g_loc set per cell (nonlocal_fluidity.hpp), Δ_f is the
// mean of the two cells' (the cell's own at a boundary) and μ(I_f) is replaced by the flow rule's
// μ_Δ(I_f) of γ̇ = μ (g_loc(μ) + Δ_f) (nonlocal_flow_rule.hpp); Δ = 0 is the local law.
// φ (and so P) is frozen inside a solve; the continuation updates it from φ(I) between solves.
// residual() is the net force per unit volume on each cell; jacobian() is its exact derivative.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "granflow/continuum/cross_section_grid.hpp"
#include "granflow/continuum/local_rheology.hpp"
#include "granflow/continuum/pressure.hpp"

namespace granflow::continuum {

enum class SideCondition { coulomb, no_slip, frictionless, symmetry };

// g = Σ w_i u_{cell_i}: a gradient as a linear form of at most six cell values.
struct GradientForm {
  int n = 0;
  int cell[6] = {0, 0, 0, 0, 0, 0};
  double w[6] = {0, 0, 0, 0, 0, 0};
  void add(int c, double weight);
  double operator()(const double* u) const;
};

// A face carrying a viscous flux τ_f = μ(I) P g_n / |γ̇|_ε: +τ_f A acts on the cell below/west of
// it (lower), −τ_f A on the cell above/east (upper); −1 means a boundary (base, no-slip wall).
struct ViscousFace {
  GradientForm normal, tangential;
  int lower = -1, upper = -1;
  double area = 0.0;      // per unit length in x
  double y = 0.0, z = 0.0;
  int law = 0;            // index into the face laws
  // The face pressure: P at y-face y_face, or the mean of the cell pressures p_cell_a, p_cell_b.
  int y_face = -1, p_cell_a = -1, p_cell_b = -1;
};

// The flux of one face and its derivatives; I and |γ̇| (unregularised) for diagnostics.
struct FaceFlux {
  double tau = 0.0, dtau_dgn = 0.0, dtau_dgt = 0.0;
  double I = 0.0, shear_rate = 0.0, stress_ratio = 0.0;
};
// excess_fluidity: the nonlocal Δ at the face (0: the local law).
FaceFlux face_flux(double gn, double gt, double P, const LocalRheology& law, double epsilon, double d, double rho_p,
                   double excess_fluidity = 0.0);

struct MomentumBalanceSpec {
  CrossSectionGrid grid;
  SideCondition west = SideCondition::coulomb, east = SideCondition::coulomb;  // z_min, z_max
  double wall_friction = 0.0;  // μw
  // μw of each row j, where it varies with height (the lateral stress wall law: μpw f K*(y_j));
  // empty: wall_friction on every row.
  std::vector<double> wall_friction_rows;
  double g_sin = 0.0, g_cos = 1.0;
  double rho_p = 1.0, d = 1.0;
  std::vector<LocalRheology> cell_laws;  // one per cell
};

class MomentumBalance {
 public:
  explicit MomentumBalance(MomentumBalanceSpec spec);

  const MomentumBalanceSpec& spec() const { return spec_; }
  const CrossSectionGrid& grid() const { return spec_.grid; }
  int size() const { return spec_.grid.cells(); }
  // Widest |row − column| of the Jacobian (for a banded solver).
  int bandwidth() const { return spec_.grid.nz() == 1 ? 1 : spec_.grid.nz() + 1; }

  // Freeze φ (per cell) and recompute the pressure from it.
  void set_phi(const Eigen::VectorXd& phi);
  const Eigen::VectorXd& phi() const { return phi_; }
  const PressureField& pressure() const { return pressure_; }
  void set_regularisation(double epsilon, double slip_delta) {
    epsilon_ = epsilon;
    delta_ = slip_delta;
  }
  double epsilon() const { return epsilon_; }
  // The nonlocal excess fluidity Δ = g − g_loc per cell, or an empty vector for the local law.
  void set_excess_fluidity(const Eigen::VectorXd& excess_cells);
  double slip_delta() const { return delta_; }

  // r_c = (Σ face forces on c)/V_c + ρp φ_c g sin β
  void residual(const double* u, double* r) const;
  // Calls add(row, column, ∂r_row/∂u_column) for every entry of the (fixed) sparsity pattern.
  void jacobian(const double* u, const std::function<void(int, int, double)>& add) const;

  // Per-face states for diagnostics and φ(I).
  const std::vector<ViscousFace>& faces() const { return faces_; }
  FaceFlux flux(std::size_t face, const double* u) const;
  const LocalRheology& face_law(const ViscousFace& f) const { return face_laws_[f.law]; }
  double face_pressure(std::size_t face) const { return face_pressures_[face]; }
  // The wall shear stress on cell c at a Coulomb wall (μw P s_δ(u_c), opposing u).
  double coulomb_stress(int c, const double* u) const;
  // μw of row j, and a new μw per row (ny values, each ≥ 0; the problem keeps its address).
  double wall_friction(int j) const {
    return spec_.wall_friction_rows.empty() ? spec_.wall_friction : spec_.wall_friction_rows[std::size_t(j)];
  }
  void set_wall_friction_rows(std::vector<double> rows);
  bool is_coulomb(SideCondition s) const { return s == SideCondition::coulomb; }

  // The mean of a face quantity over each cell's y-faces that carry a gradient (the base and the
  // interior ones; their |γ̇| has the normal and the averaged tangential component), e.g. the cell
  // inertial number I_c = cell_mean(u, &FaceFlux::I), and φ(I_c). In 1D each face has exactly the
  // stress ratio tan β, so I_c = Iβ and φ is uniform; a z-independent 2D problem gives the same.
  Eigen::VectorXd cell_mean(const double* u, double FaceFlux::*quantity) const;
  Eigen::VectorXd phi_from_flow(const double* u) const;

 private:
  // The faces with their gradient forms: the cell-centred gradients ∂u/∂y and ∂u/∂z as forms
  // (the tangential parts of the faces), then the y-faces (base and interior) and the z-faces
  // (interior and no-slip walls).
  void build_faces();
  void cell_gradient_forms(std::vector<GradientForm>& gy, std::vector<GradientForm>& gz) const;
  void add_y_faces(const std::vector<GradientForm>& gz);
  void add_z_faces(const std::vector<GradientForm>& gy);
  MomentumBalanceSpec spec_;
  std::vector<ViscousFace> faces_;
  std::vector<LocalRheology> face_laws_;
  std::vector<double> face_pressures_;
  std::vector<double> face_excess_fluidity_;  // Δ_f; empty: the local law
  Eigen::VectorXd phi_;
  PressureField pressure_;
  Eigen::VectorXd volume_;
  double epsilon_ = 1e-3, delta_ = 1e-3;
};

}  // namespace granflow::continuum
