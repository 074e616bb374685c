#include "granflow/continuum/momentum_balance.hpp"

#include <cmath>

#include "granflow/continuum/nonlocal_flow_rule.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum {

void GradientForm::add(int c, double weight) {
  for (int i = 0; i < n; ++i) {
    if (cell[i] == c) {
      w[i] += weight;
      return;
    }
  }
  if (n == 6) throw Error("continuum: gradient stencil overflow", ErrorKind::internal);
  cell[n] = c;
  w[n] = weight;
  ++n;
}

double GradientForm::operator()(const double* u) const {
  double g = 0.0;
  for (int i = 0; i < n; ++i) g += w[i] * u[cell[i]];
  return g;
}

FaceFlux face_flux(double gn, double gt, double P, const LocalRheology& law, double epsilon, double d, double rho_p,
                   double excess_fluidity) {
  FaceFlux f;
  const double s2 = gn * gn + gt * gt;
  const double s = std::sqrt(s2);                  // |γ̇|
  const double se = std::sqrt(s2 + epsilon * epsilon);  // |γ̇|_ε
  const double scale = d / std::sqrt(P / rho_p);   // I = |γ̇| d / √(P/ρp)
  // μ(I), or with a nonlocal excess fluidity Δ the flow rule's μ_Δ(I) at D = Δ d/√(P/ρp)
  const NonlocalFriction friction = nonlocal_friction(s * scale, excess_fluidity * scale, law);
  const double mu = friction.mu, dmu_dI = friction.slope;
  // τ = μ(I) P g_n / |γ̇|_ε
  f.tau = mu * P * gn / se;
  const double se3 = se * se * se;
  // ∂τ/∂g_n = P [μ'(I) (d/√(P/ρp)) (g_n/|γ̇|) g_n/|γ̇|_ε + μ (1/|γ̇|_ε − g_n²/|γ̇|_ε³)]
  // ∂τ/∂g_t = P [μ'(I) (d/√(P/ρp)) (g_t/|γ̇|) g_n/|γ̇|_ε − μ g_n g_t/|γ̇|_ε³]
  const double dI_term = s > 0.0 ? dmu_dI * scale * gn / (s * se) : 0.0;
  f.dtau_dgn = P * (dI_term * gn + mu * (1.0 / se - gn * gn / se3));
  f.dtau_dgt = P * (dI_term * gt - mu * gn * gt / se3);
  f.I = s * scale;
  f.shear_rate = s;
  f.stress_ratio = mu * s / se;  // |τ|/P of the regularised law
  return f;
}

MomentumBalance::MomentumBalance(MomentumBalanceSpec spec) : spec_(std::move(spec)) {
  if (static_cast<int>(spec_.cell_laws.size()) != spec_.grid.cells())
    throw Error("continuum: one rheology per cell is needed", ErrorKind::internal);
  const auto& g = spec_.grid;
  volume_.resize(g.cells());
  for (int j = 0; j < g.ny(); ++j)
    for (int k = 0; k < g.nz(); ++k) volume_[g.index(j, k)] = g.dy(j) * g.dz(k);
  build_faces();
  set_phi(Eigen::VectorXd::Constant(g.cells(), spec_.cell_laws[0].p.phi_max));
  set_wall_friction_rows(std::move(spec_.wall_friction_rows));
}

namespace {

// The mean of two forms: a face's tangential gradient from the two cells beside it.
GradientForm mean_form(const GradientForm& a, const GradientForm& b) {
  GradientForm m;
  for (int i = 0; i < a.n; ++i) m.add(a.cell[i], 0.5 * a.w[i]);
  for (int i = 0; i < b.n; ++i) m.add(b.cell[i], 0.5 * b.w[i]);
  return m;
}

}  // namespace

void MomentumBalance::build_faces() {
  std::vector<GradientForm> gy, gz;
  cell_gradient_forms(gy, gz);
  faces_.clear();
  face_laws_.clear();
  add_y_faces(gz);
  add_z_faces(gy);
}

void MomentumBalance::cell_gradient_forms(std::vector<GradientForm>& gy, std::vector<GradientForm>& gz) const {
  const auto& g = spec_.grid;
  const int ny = g.ny(), nz = g.nz();
  const double H = g.height;
  // Centred gradients at cell centres as forms; a boundary contributes its value and position:
  // no slip u = 0 on the face; stress free / frictionless / symmetry mirror the cell (zero normal
  // gradient on the face); Coulomb one-sided (the cell itself at its own centre).
  auto centred = [](int c_minus, double x_minus, int c_plus, double x_plus) {
    GradientForm f;
    double dx = x_plus - x_minus;
    if (!(dx > 1e-300)) return f;
    if (c_plus >= 0) f.add(c_plus, 1.0 / dx);
    if (c_minus >= 0) f.add(c_minus, -1.0 / dx);
    return f;
  };
  gy.assign(g.cells(), GradientForm{});
  gz.assign(g.cells(), GradientForm{});
  for (int j = 0; j < ny; ++j) {
    for (int k = 0; k < nz; ++k) {
      int c = g.index(j, k);
      // y: south is the base (u = 0 at y = 0) or the cell below; north the surface (mirror) or above
      int cs = j > 0 ? g.index(j - 1, k) : -1;
      double ys = j > 0 ? g.y[j - 1] : 0.0;
      int cn = j < ny - 1 ? g.index(j + 1, k) : c;
      double yn = j < ny - 1 ? g.y[j + 1] : 2.0 * H - g.y[j];
      gy[c] = centred(cs, ys, cn, yn);
      auto side = [&](SideCondition s, double face, int& cell, double& pos) {
        switch (s) {
          case SideCondition::no_slip: cell = -1; pos = face; break;
          case SideCondition::coulomb: cell = c; pos = g.z[k]; break;
          case SideCondition::frictionless:
          case SideCondition::symmetry: cell = c; pos = 2.0 * face - g.z[k]; break;
        }
      };
      int cw = -1, ce = -1;
      double zw = 0.0, ze = 0.0;
      if (k > 0) {
        cw = g.index(j, k - 1);
        zw = g.z[k - 1];
      } else {
        side(spec_.west, g.z_faces[0], cw, zw);
      }
      if (k < nz - 1) {
        ce = g.index(j, k + 1);
        ze = g.z[k + 1];
      } else {
        side(spec_.east, g.z_faces[nz], ce, ze);
      }
      gz[c] = centred(cw, zw, ce, ze);
    }
  }
}

void MomentumBalance::add_y_faces(const std::vector<GradientForm>& gz) {
  const auto& g = spec_.grid;
  const int ny = g.ny(), nz = g.nz();
  const auto& laws = spec_.cell_laws;
  // y-faces: the base (j = 0) and the interior faces; the surface carries no stress.
  for (int j = 0; j < ny; ++j) {
    for (int k = 0; k < nz; ++k) {
      ViscousFace f;
      int c = g.index(j, k);
      f.upper = c;
      f.area = g.dz(k);
      f.y = g.y_faces[j];
      f.z = g.z[k];
      f.y_face = j * nz + k;
      if (j == 0) {
        f.normal.add(c, 1.0 / g.y[0]);  // (u_0 − 0)/(y_0 − 0); g_t = 0 on the no-slip base
        face_laws_.push_back(laws[c]);
      } else {
        int b = g.index(j - 1, k);
        f.lower = b;
        f.normal.add(c, 1.0 / (g.y[j] - g.y[j - 1]));
        f.normal.add(b, -1.0 / (g.y[j] - g.y[j - 1]));
        f.tangential = mean_form(gz[b], gz[c]);
        face_laws_.push_back(LocalRheology::between(laws[b], laws[c]));
      }
      f.law = static_cast<int>(face_laws_.size()) - 1;
      faces_.push_back(f);
    }
  }
}

void MomentumBalance::add_z_faces(const std::vector<GradientForm>& gy) {
  const auto& g = spec_.grid;
  const int ny = g.ny(), nz = g.nz();
  const auto& laws = spec_.cell_laws;
  // z-faces: interior ones and no-slip walls.
  for (int j = 0; j < ny; ++j) {
    for (int k = 0; k <= nz; ++k) {
      ViscousFace f;
      f.area = g.dy(j);
      f.y = g.y[j];
      f.z = g.z_faces[k];
      if (k > 0 && k < nz) {
        int w = g.index(j, k - 1), e = g.index(j, k);
        f.lower = w;
        f.upper = e;
        f.normal.add(e, 1.0 / (g.z[k] - g.z[k - 1]));
        f.normal.add(w, -1.0 / (g.z[k] - g.z[k - 1]));
        f.tangential = mean_form(gy[w], gy[e]);
        f.p_cell_a = w;
        f.p_cell_b = e;
        face_laws_.push_back(LocalRheology::between(laws[w], laws[e]));
      } else {
        SideCondition s = k == 0 ? spec_.west : spec_.east;
        if (s != SideCondition::no_slip) continue;
        int c = g.index(j, k == 0 ? 0 : nz - 1);
        if (k == 0) {
          f.upper = c;
          f.normal.add(c, 1.0 / (g.z[0] - g.z_faces[0]));  // (u_c − 0)/(z_c − z_wall)
        } else {
          f.lower = c;
          f.normal.add(c, -1.0 / (g.z_faces[nz] - g.z[nz - 1]));  // (0 − u_c)/(z_wall − z_c)
        }
        f.p_cell_a = f.p_cell_b = c;
        face_laws_.push_back(laws[c]);
      }
      f.law = static_cast<int>(face_laws_.size()) - 1;
      faces_.push_back(f);
    }
  }
}

void MomentumBalance::set_phi(const Eigen::VectorXd& phi) {
  if (phi.size() != size()) throw Error("continuum: φ does not match the grid", ErrorKind::internal);
  phi_ = phi;
  pressure_ = lithostatic_pressure(spec_.grid, phi_, spec_.rho_p * spec_.g_cos);
  face_pressures_.resize(faces_.size());
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const ViscousFace& f = faces_[i];
    face_pressures_[i] = f.y_face >= 0 ? pressure_.at_y_faces[f.y_face]
                                       : 0.5 * (pressure_.at_cells[f.p_cell_a] + pressure_.at_cells[f.p_cell_b]);
  }
}

FaceFlux MomentumBalance::flux(std::size_t i, const double* u) const {
  const ViscousFace& f = faces_[i];
  return face_flux(f.normal(u), f.tangential(u), face_pressures_[i], face_laws_[f.law], epsilon_, spec_.d, spec_.rho_p,
                   face_excess_fluidity_.empty() ? 0.0 : face_excess_fluidity_[i]);
}

void MomentumBalance::set_excess_fluidity(const Eigen::VectorXd& excess_cells) {
  face_excess_fluidity_.clear();
  if (excess_cells.size() == 0) return;
  if (excess_cells.size() != size() || !excess_cells.allFinite())
    throw Error("continuum: the excess fluidity must be finite in every cell", ErrorKind::internal);
  face_excess_fluidity_.resize(faces_.size());
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const ViscousFace& f = faces_[i];
    face_excess_fluidity_[i] = f.lower >= 0 && f.upper >= 0 ? 0.5 * (excess_cells[f.lower] + excess_cells[f.upper])
                                                            : excess_cells[f.lower >= 0 ? f.lower : f.upper];
  }
}

double MomentumBalance::coulomb_stress(int c, const double* u) const {
  // τ_w = μw(y) P s_δ(u),  s_δ(u) = u/√(u² + δ²)
  return wall_friction(c / spec_.grid.nz()) * pressure_.at_cells[c] * u[c] / std::sqrt(u[c] * u[c] + delta_ * delta_);
}

void MomentumBalance::set_wall_friction_rows(std::vector<double> rows) {
  if (!rows.empty() && rows.size() != std::size_t(spec_.grid.ny()))
    throw Error("continuum: the wall friction needs one value per row", ErrorKind::internal);
  for (double mu_w : rows)
    if (!(mu_w >= 0.0) || !std::isfinite(mu_w))
      throw Error("continuum: a row's wall friction is negative or not finite", ErrorKind::internal);
  spec_.wall_friction_rows = std::move(rows);
}

void MomentumBalance::residual(const double* u, double* r) const {
  const auto& g = spec_.grid;
  const int n = size();
  for (int c = 0; c < n; ++c) r[c] = 0.0;
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const ViscousFace& f = faces_[i];
    double force = flux(i, u).tau * f.area;
    if (f.lower >= 0) r[f.lower] += force;
    if (f.upper >= 0) r[f.upper] -= force;
  }
  for (int j = 0; j < g.ny(); ++j) {
    if (spec_.west == SideCondition::coulomb) {
      int c = g.index(j, 0);
      r[c] -= coulomb_stress(c, u) * g.dy(j);
    }
    if (spec_.east == SideCondition::coulomb) {
      int c = g.index(j, g.nz() - 1);
      r[c] -= coulomb_stress(c, u) * g.dy(j);
    }
  }
  // r_c = force/V_c + ρp φ g sin β
  for (int c = 0; c < n; ++c) r[c] = r[c] / volume_[c] + spec_.rho_p * phi_[c] * spec_.g_sin;
}

void MomentumBalance::jacobian(const double* u, const std::function<void(int, int, double)>& add) const {
  const auto& g = spec_.grid;
  for (int c = 0; c < size(); ++c) add(c, c, 0.0);  // the diagonal is always in the pattern
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const ViscousFace& f = faces_[i];
    FaceFlux q = flux(i, u);
    auto spread = [&](int row, double sign) {
      if (row < 0) return;
      double s = sign * f.area / volume_[row];
      for (int m = 0; m < f.normal.n; ++m) add(row, f.normal.cell[m], s * q.dtau_dgn * f.normal.w[m]);
      for (int m = 0; m < f.tangential.n; ++m) add(row, f.tangential.cell[m], s * q.dtau_dgt * f.tangential.w[m]);
    };
    spread(f.lower, 1.0);
    spread(f.upper, -1.0);
  }
  // ∂/∂u of −μw P s_δ(u) Δy / V:  s_δ′(u) = δ²/(u² + δ²)^{3/2}
  auto wall = [&](int c, int j) {
    double q = u[c] * u[c] + delta_ * delta_;
    double ds = delta_ * delta_ / (q * std::sqrt(q));
    add(c, c, -wall_friction(j) * pressure_.at_cells[c] * ds * g.dy(j) / volume_[c]);
  };
  for (int j = 0; j < g.ny(); ++j) {
    if (spec_.west == SideCondition::coulomb) wall(g.index(j, 0), j);
    if (spec_.east == SideCondition::coulomb) wall(g.index(j, g.nz() - 1), j);
  }
}

Eigen::VectorXd MomentumBalance::cell_mean(const double* u, double FaceFlux::*quantity) const {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(size()), count = Eigen::VectorXd::Zero(size());
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    if (faces_[i].y_face < 0) continue;  // y-faces only: their |γ̇| has both components
    double I = flux(i, u).*quantity;
    for (int c : {faces_[i].lower, faces_[i].upper}) {
      if (c < 0) continue;
      sum[c] += I;
      count[c] += 1.0;
    }
  }
  return sum.cwiseQuotient(count.cwiseMax(1.0));
}

Eigen::VectorXd MomentumBalance::phi_from_flow(const double* u) const {
  Eigen::VectorXd I = cell_mean(u, &FaceFlux::I), phi(size());
  for (int c = 0; c < size(); ++c) phi[c] = spec_.cell_laws[c].phi(I[c]);
  return phi;
}

}  // namespace granflow::continuum
