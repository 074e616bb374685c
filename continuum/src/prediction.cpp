#include "granflow/continuum/prediction.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "granflow/continuum/anderson_acceleration.hpp"
#include "granflow/continuum/continuation.hpp"
#include "granflow/continuum/height_from_particle_count.hpp"
#include "granflow/continuum/momentum_balance.hpp"
#include "granflow/continuum/nonlocal_fluidity.hpp"
#include "granflow/continuum/nonlocal_newton.hpp"
#include "granflow/continuum/order_field.hpp"
#include "granflow/fitting/nonlocal_amplitude.hpp"
#include "granflow/io/error.hpp"

namespace granflow::continuum {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

struct Physics {
  double beta, g_sin, g_cos, rho_p, d, width, length, mu_w;
  SideCondition wall;
};

Physics physics_of(const io::Scene& scene) {
  Physics p;
  p.beta = io::inclination_rad(scene.channel);
  p.g_sin = std::sin(p.beta);  // g = 1
  p.g_cos = std::cos(p.beta);
  p.rho_p = io::kParticleDensity;
  p.d = scene.particles.diameter;
  p.width = scene.channel.width;
  p.length = scene.channel.length;
  p.mu_w = scene.channel.wall_friction;
  const io::WallCondition w = scene.continuum.wall_condition;
  p.wall = w == io::WallCondition::no_slip                                 ? SideCondition::no_slip
           : w == io::WallCondition::frictionless || p.mu_w == 0.0 ? SideCondition::frictionless
                                                                   : SideCondition::coulomb;
  return p;
}

// Which reduced problem the scene allows (see prediction.hpp).
Reduction reduction_for(const Physics& p, const io::SectionMap& q6, bool allowed) {
  if (!allowed) return Reduction::full_width;
  const int nz = static_cast<int>(q6.cols());
  bool z_independent = p.wall == SideCondition::frictionless;
  for (int j = 0; j < q6.rows() && z_independent; ++j)
    for (int k = 1; k < nz; ++k) z_independent = z_independent && q6(j, k) == q6(j, 0);
  if (z_independent) return Reduction::one_d;
  bool symmetric = nz % 2 == 0;
  for (int j = 0; j < q6.rows() && symmetric; ++j)
    for (int k = 0; k < nz / 2; ++k) symmetric = symmetric && std::abs(q6(j, k) - q6(j, nz - 1 - k)) <= 1e-12;
  return symmetric ? Reduction::half_width : Reduction::full_width;
}

MomentumBalanceSpec spec_for(const Physics& p, const CrossSectionGrid& grid, SideCondition west, SideCondition east,
                             std::vector<LocalRheology> laws) {
  MomentumBalanceSpec s;
  s.grid = grid;
  s.west = west;
  s.east = east;
  s.wall_friction = p.mu_w;
  s.g_sin = p.g_sin;
  s.g_cos = p.g_cos;
  s.rho_p = p.rho_p;
  s.d = p.d;
  s.cell_laws = std::move(laws);
  return s;
}

// The rheology on the full grid at one height: the grid, its q6 map and each cell's law.
struct SectionLaws {
  CrossSectionGrid grid;
  io::SectionMap q6;
  std::vector<LocalRheology> laws;
};

SectionLaws section_laws(const io::Scene& scene, const Physics& p, const fitting::Rheology& rheology,
                         const Q6Source& q6, double height) {
  const auto& cs = scene.continuum;
  const int ny = static_cast<int>(cs.ny), nz = static_cast<int>(cs.nz);
  SectionLaws s;
  s.grid = make_grid(ny, nz, height, -0.5 * p.width, 0.5 * p.width, cs.stretching, true, true);
  s.q6 = q6_on_grid(q6, s.grid);
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < nz; ++k) {
      LocalRheology law = LocalRheology::at(rheology, s.q6(j, k), cs.phi_floor);
      const auto& lp = law.p;
      if (!(lp.mu_m > lp.mu_s && lp.I0 > 0.0 && lp.b > 0.0 && lp.a >= 0.0 && lp.phi_max > cs.phi_floor))
        throw Error(q6.source + ": q6 = " + number(s.q6(j, k)) +
                        " gives a rheology without μm > μs > 0, I0 > 0, b > 0, φmax > phi_floor (extrapolated too far)",
                    ErrorKind::bad_input);
      s.laws.push_back(law);
    }
  return s;
}

// No steady state: at the free surface P → 0, the walls carry nothing, and a layer whose stress
// ratio tan β is at least μm everywhere accelerates.
void require_steady_state_possible(const Physics& p, const SectionLaws& section) {
  double mu_m_max = 0.0;
  for (const auto& law : section.laws) mu_m_max = std::max(mu_m_max, law.p.mu_m);
  const double tan_beta = std::tan(p.beta);
  if (tan_beta >= mu_m_max)
    throw Error("no steady state: tan β = " + number(tan_beta) + " ≥ μm = " + number(mu_m_max) +
                    " everywhere, and the walls cannot hold the surface layer (P → 0 there): the flow accelerates",
                ErrorKind::no_solution);
}

// Gravity cannot overcome μs anywhere (or there is no gravity along the slope).
bool everywhere_at_rest(const Physics& p, const SectionLaws& section) {
  double mu_s_min = HUGE_VAL;
  for (const auto& law : section.laws) mu_s_min = std::min(mu_s_min, law.p.mu_s);
  return std::tan(p.beta) <= mu_s_min || p.g_sin == 0.0;
}

// The solved problem: its grid, its sides, and the laws of the full-grid columns it stands for.
MomentumBalance build_reduced(Reduction reduction, const Physics& p, const io::Scene& scene, double H,
                              const std::vector<LocalRheology>& full_laws) {
  const int ny = static_cast<int>(scene.continuum.ny), nz = static_cast<int>(scene.continuum.nz);
  const double s = scene.continuum.stretching;
  std::vector<int> columns;
  CrossSectionGrid grid;
  SideCondition west = p.wall, east = p.wall;
  if (reduction == Reduction::one_d) {
    grid = make_grid(ny, 1, H, -0.5 * p.width, 0.5 * p.width, s, false, false);
    columns = {0};
    west = east = SideCondition::frictionless;
  } else if (reduction == Reduction::half_width) {
    grid = make_grid(ny, nz / 2, H, 0.0, 0.5 * p.width, s, false, true);
    for (int k = 0; k < nz / 2; ++k) columns.push_back(nz / 2 + k);
    west = SideCondition::symmetry;
  } else {
    grid = make_grid(ny, nz, H, -0.5 * p.width, 0.5 * p.width, s, true, true);
    for (int k = 0; k < nz; ++k) columns.push_back(k);
  }
  std::vector<LocalRheology> laws;
  for (int j = 0; j < ny; ++j)
    for (int c : columns) laws.push_back(full_laws[j * nz + c]);
  return MomentumBalance(spec_for(p, grid, west, east, std::move(laws)));
}

// Initial guess and φ: the Bagnold profile of each cell's law at a stress ratio tan β held inside
// (μs, μm): u = (2/3)(I*/d)√(φ* g cos β)[H^{3/2} − (H − y)^{3/2}], I* = I0 (μ* − μs)/(μm − μ*).
void bagnold_guess(const MomentumBalance& problem, const Physics& p, Eigen::VectorXd& u, Eigen::VectorXd& phi) {
  const auto& g = problem.grid();
  const double H = g.height, tan_beta = std::tan(p.beta);
  u.resize(g.cells());
  phi.resize(g.cells());
  for (int j = 0; j < g.ny(); ++j) {
    for (int k = 0; k < g.nz(); ++k) {
      int c = g.index(j, k);
      const LocalRheology& law = problem.spec().cell_laws[c];
      double span = law.p.mu_m - law.p.mu_s;
      double mu_star = std::clamp(tan_beta, law.p.mu_s + 0.05 * span, law.p.mu_s + 0.9 * span);
      double I_star = std::min(fitting::inertial_number_for_friction(mu_star, law.p), law.I_floor);
      phi[c] = law.phi(I_star);
      u[c] = 2.0 / 3.0 * I_star / p.d * std::sqrt(phi[c] * p.g_cos) *
             (std::pow(H, 1.5) - std::pow(H - g.y[j], 1.5));
    }
  }
}

// ∫∫ φ dy dz over the full width (a reduced grid stands for the full width in proportion)
double full_width_volume(const MomentumBalance& problem, double full_width) {
  const auto& g = problem.grid();
  double v = 0.0;
  for (int j = 0; j < g.ny(); ++j)
    for (int k = 0; k < g.nz(); ++k) v += problem.phi()[g.index(j, k)] * g.dy(j) * g.dz(k);
  return v * full_width / g.width();
}

constexpr double kBulkWallDistance = 2.0;  // d: the lateral stress wall law's bulk cells (as its fit's bins)
// The lateral stress wall law's rows are settled when no row's μw moves by more than this
// fraction of the largest between two solves: a hundredth of the law's own relative standard
// error (its k0 are known to 2–4 %, data/rheology/README.md), and above the rows' scatter from
// the solves' own tolerance (≈ 2e-5 on the ordered μpw = 0.15 flow).
constexpr double kWallRowTolerance = 1e-4;
constexpr int kMaxLaggedSolves = 80;  // re-solves for the lagged height and walls

// Everything the steady solve works on: the scene's inputs, the height (given, or iterated from the
// particle count), the full-grid laws at that height, and the reduced problem with its state.
struct SteadySolve {
  const io::Scene& scene;
  const fitting::Rheology& rheology;
  const Q6Source& q6;
  Physics p;
  Reduction reduction = Reduction::full_width;
  bool height_from_count = false;
  double particle_volume = 0.0;
  double H = 0.0;
  SectionLaws section;
  MomentumBalance reduced;
  Eigen::VectorXd u, phi;
  Eigen::VectorXd fluidity;  // the nonlocal rheology's g on the reduced grid (empty: local)
  Eigen::VectorXd excess_fluidity;  // its Δ = g − g_loc, which the flow was solved with
  std::vector<double> wall_rows;    // the lateral stress wall law's μw per row (empty: the constant μw)

  // The walls follow the bulk's lateral stress: [continuum] wall_law = "lateral_stress" on Coulomb walls.
  bool follows_lateral_stress() const {
    return scene.continuum.wall_law == io::WallLaw::lateral_stress && reduced.is_coulomb(reduced.spec().east);
  }
  // μw(y_j) = μw ⟨K*(I_c, q6)⟩_j: the scene's μw (μpw f) times the lateral stress ratio averaged over
  // the row's bulk cells — those at least 2 d from both sidewalls, else the column nearest the
  // centre line — at the cell inertial numbers I_c of the state u (fitting/lateral_stress_ratio.hpp).
  std::vector<double> lateral_wall_friction() const {
    const auto& g = reduced.grid();
    const fitting::LateralStressRatio& law = *rheology.lateral_stress_ratio;
    const Eigen::VectorXd I = reduced.cell_mean(u.data(), &FaceFlux::I);
    std::vector<int> bulk;
    double nearest = HUGE_VAL;
    for (int k = 0; k < g.nz(); ++k) nearest = std::min(nearest, std::abs(g.z[k]));
    for (int k = 0; k < g.nz(); ++k)
      if (0.5 * p.width - std::abs(g.z[k]) >= kBulkWallDistance * p.d) bulk.push_back(k);
    if (bulk.empty())
      for (int k = 0; k < g.nz(); ++k)
        if (std::abs(g.z[k]) == nearest) bulk.push_back(k);
    std::vector<double> rows(std::size_t(g.ny()));
    for (int j = 0; j < g.ny(); ++j) {
      double sum = 0.0;
      for (int k : bulk) {
        const int c = g.index(j, k);
        sum += law.at(I[c], rheology.order_weight(reduced.spec().cell_laws[c].p.q6));
      }
      rows[std::size_t(j)] = std::max(0.0, p.mu_w * sum / double(bulk.size()));
    }
    return rows;
  }
  // The rows at the current state, taken only where they moved by more than kWallRowTolerance
  // (so that the rows, once settled, stay fixed while H settles); returns that change,
  // max_j |Δμw_j| / max_j μw_j (0 without the law).
  double update_wall_rows() {
    if (!follows_lateral_stress()) return 0.0;
    std::vector<double> rows = lateral_wall_friction();
    double change = 0.0, largest = 0.0;
    for (std::size_t j = 0; j < rows.size(); ++j) {
      largest = std::max(largest, rows[j]);
      change = std::max(change, wall_rows.empty() ? HUGE_VAL : std::abs(rows[j] - wall_rows[j]));
    }
    change = largest > 0.0 ? change / largest : 0.0;
    if (change > kWallRowTolerance || wall_rows.empty()) wall_rows = std::move(rows);
    return change;
  }

  // H ← H V_particles / (Lx ∫∫ φ): the height the particle count fills at the current φ.
  double height_for_mass() const { return H * particle_volume / (p.length * full_width_volume(reduced, p.width)); }
  // The laws and the reduced problem rebuilt at a new height, φ kept (same grid, walls and
  // Jacobian pattern: the reduced problem keeps its address, so one KINSOL set-up serves all).
  void rebuild_at(double height, const Eigen::VectorXd& phi_kept) {
    H = height;
    section = section_laws(scene, p, rheology, q6, H);
    reduced = build_reduced(reduction, p, scene, H, section.laws);
    reduced.set_phi(phi_kept);
    reduced.set_wall_friction_rows(wall_rows);
  }
};

// H: given, or a first estimate from the particle volume at the mean φmax.
double initial_height(const io::Scene& scene, const fitting::Rheology& rheology, double particle_volume) {
  if (scene.continuum.height) return *scene.continuum.height;
  return height_for_volume(particle_volume, scene.channel.length, scene.channel.width,
                           0.5 * (rheology.disordered.phi_max + rheology.ordered.phi_max));
}

// At rest everywhere: u = 0, φ = φ(0) = φmax, lithostatic P; H from the mass at that φ.
void solve_at_rest(SteadySolve& s) {
  s.u.setZero();
  for (int c = 0; c < s.reduced.size(); ++c) s.phi[c] = s.reduced.spec().cell_laws[c].phi(0.0);
  s.reduced.set_phi(s.phi);
  if (s.height_from_count)
    s.rebuild_at(s.H * (s.particle_volume / (s.p.length * full_width_volume(s.reduced, s.p.width))), s.phi);
}

// The mass balance H = F(H), F(H) = H V_particles/(Lx ∫∫ φ) at the flow of height H. Its plain
// iteration converges linearly at the rate F′(H), which approaches 1 where φ(I) is steep in the
// flow's depth (0.74 per step on an ordered bed, 90 steps to 1e-12). With two iterates the secant
// step on r(H) = F(H) − H,
//   H_new = H − r (H − H_prev) / (r − r_prev),
// is taken when it is finite and moves no more than ten plain steps; otherwise the plain step F(H).
double next_height(double H, double F, double H_prev, double F_prev, bool have_prev) {
  const double r = F - H, r_prev = F_prev - H_prev;
  if (!have_prev || r == r_prev) return F;
  const double secant = H - r * (H - H_prev) / (r - r_prev);
  if (!std::isfinite(secant) || !(secant > 0.0) || std::abs(secant - H) > 10.0 * std::abs(r)) return F;
  return secant;
}

// A solved steady state another solve of the same scene may start from (a pass of the coupled
// order field, whose laws differ from the last pass's by little): the reduced problem it was
// solved on, its height, state and final regularisation.
struct WarmStart {
  Reduction reduction = Reduction::full_width;
  double H = 0.0;
  Eigen::VectorXd u, phi;
  double epsilon = 0.0, flow_rate_change = 0.0;
  std::string regularisation_limited_by;
  std::vector<double> wall_rows;  // the lateral stress wall law's μw per row (empty: the constant μw)
};

// The first level of the steady flow. Cold: the continuation of the regularisation from the
// Bagnold guess. Warm: Newton at the warm start's final ε from its state, which keeps that ε and
// its last measured regularisation error; where Newton cannot reach it from there, the cold path.
ContinuationResult solve_first_level(SteadySolve& s, const ContinuationOptions& copt, const WarmStart* warm,
                                     std::unique_ptr<KinsolSteadySolver>& newton) {
  SolverStats tried;
  if (warm) {
    const Eigen::VectorXd u_cold = s.u;
    s.u = warm->u;
    s.reduced.set_phi(warm->phi);
    s.reduced.set_regularisation(warm->epsilon, warm->epsilon * s.p.d);
    try {
      solve_level(s.reduced, s.u, newton_first(copt), tried, &newton);
      ContinuationResult cr;
      cr.stats = tried;
      cr.epsilon = warm->epsilon;
      cr.flow_rate = solid_flow_rate(s.reduced, s.u);
      cr.flow_rate_change = warm->flow_rate_change;
      cr.regularisation_limited_by = warm->regularisation_limited_by;
      return cr;
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::no_solution) throw;
      s.u = u_cold;
    }
  }
  s.reduced.set_phi(s.phi);
  ContinuationResult cr = solve_with_continuation(s.reduced, s.u, copt, &newton);
  cr.stats = tried += cr.stats;
  return cr;
}

// The steady flow: the first level (solve_first_level), then the lagged conditions — the mass
// balance for H (next_height) and, under the lateral stress wall law, each row's μw from the
// solved state (SteadySolve::update_wall_rows) — each change re-solved at the final ε, by Newton
// from the last state, or where Newton cannot follow, by the continuation again from that state.
// The walls' rows start from the warm start's, else from the Bagnold guess's I.
ContinuationResult solve_flowing(SteadySolve& s, const ContinuationOptions& copt, const WarmStart* warm) {
  if (s.follows_lateral_stress()) {
    if (warm && warm->wall_rows.size() == std::size_t(s.reduced.grid().ny())) s.wall_rows = warm->wall_rows;
    else s.update_wall_rows();
    s.reduced.set_wall_friction_rows(s.wall_rows);
  }
  std::unique_ptr<KinsolSteadySolver> newton;
  ContinuationResult cr = solve_first_level(s, copt, warm, newton);
  double H_prev = 0.0, F_prev = 0.0;
  bool have_prev = false;
  for (int iteration = 0;; ++iteration) {
    const double F = s.height_from_count ? s.height_for_mass() : s.H;
    const bool height_settled = std::abs(F - s.H) <= 1e-12 * s.H;
    const double wall_change = s.update_wall_rows();
    if (height_settled && wall_change <= kWallRowTolerance) break;
    if (iteration == kMaxLaggedSolves)
      throw Error(height_settled ? "no steady state found: the walls' lateral stress did not settle"
                                 : "no steady state found: the height from the particle count did not settle",
                  ErrorKind::no_solution);
    Eigen::VectorXd phi_kept = s.reduced.phi();
    const bool walls_moved = wall_change > kWallRowTolerance;
    if (walls_moved) have_prev = false;  // the secant's last point belongs to other walls
    if (height_settled) {
      s.reduced.set_wall_friction_rows(s.wall_rows);
    } else {
      const double H_new = next_height(s.H, F, H_prev, F_prev, have_prev);
      H_prev = s.H, F_prev = F, have_prev = true;
      s.u *= std::pow(H_new / s.H, 1.5);  // the Bagnold scaling of the velocity with depth
      s.rebuild_at(H_new, phi_kept);
    }
    s.reduced.set_regularisation(cr.epsilon, cr.epsilon * s.p.d);
    const Eigen::VectorXd u_start = s.u;
    try {
      solve_level(s.reduced, s.u, newton_first(copt), cr.stats, &newton);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::no_solution) throw;
      s.u = u_start;
      s.reduced.set_phi(phi_kept);
      const SolverStats so_far = cr.stats;
      cr = solve_with_continuation(s.reduced, s.u, copt, &newton);
      SolverStats total = so_far;
      cr.stats = total += cr.stats;
    }
  }
  return cr;
}

// The solution on the full ny × nz grid: the solved columns mapped back (mirrored for half the
// width, repeated for 1D), and the full problem at the final regularisation for the diagnostics.
struct FullSection {
  Eigen::VectorXd u, phi, fluidity;  // fluidity: empty for the local rheology
  MomentumBalance problem;
};

FullSection on_full_grid(const SteadySolve& s) {
  const int ny = static_cast<int>(s.scene.continuum.ny), nz = static_cast<int>(s.scene.continuum.nz);
  const MomentumBalance& solved = s.reduced;
  Eigen::VectorXd u_full(ny * nz), phi_full(ny * nz), g_full(s.fluidity.size() ? ny * nz : 0),
      excess_full(g_full.size());
  for (int j = 0; j < ny; ++j) {
    for (int k = 0; k < nz; ++k) {
      int source;
      if (s.reduction == Reduction::one_d) source = 0;
      else if (s.reduction == Reduction::half_width) source = k >= nz / 2 ? k - nz / 2 : nz / 2 - 1 - k;
      else source = k;
      u_full[j * nz + k] = s.u[solved.grid().index(j, source)];
      phi_full[j * nz + k] = solved.phi()[solved.grid().index(j, source)];
      if (g_full.size()) {
        g_full[j * nz + k] = s.fluidity[solved.grid().index(j, source)];
        excess_full[j * nz + k] = s.excess_fluidity[solved.grid().index(j, source)];
      }
    }
  }
  FullSection full{u_full, phi_full, g_full, MomentumBalance(spec_for(s.p, s.section.grid, s.p.wall, s.p.wall, s.section.laws))};
  full.problem.set_phi(phi_full);
  full.problem.set_excess_fluidity(excess_full);
  full.problem.set_wall_friction_rows(s.wall_rows);
  full.problem.set_regularisation(std::max(solved.epsilon(), 1e-300), std::max(solved.slip_delta(), 1e-300));
  return full;
}

// Cell means of the face quantities, and which cells are static (stress ratio below μs).
struct CellDiagnostics {
  Eigen::VectorXd I, shear_rate, stress_ratio;
  std::vector<bool> is_static;
};

CellDiagnostics cell_diagnostics(FullSection& full, const std::vector<LocalRheology>& laws, Prediction& result) {
  const int cells = static_cast<int>(full.u.size());
  CellDiagnostics d;
  d.I = full.problem.cell_mean(full.u.data(), &FaceFlux::I);
  d.shear_rate = full.problem.cell_mean(full.u.data(), &FaceFlux::shear_rate);
  d.stress_ratio = full.problem.cell_mean(full.u.data(), &FaceFlux::stress_ratio);
  d.is_static.resize(cells);
  bool every_cell_static = true;
  for (int c = 0; c < cells; ++c) {
    d.is_static[c] = result.outcome == Outcome::static_bed || d.stress_ratio[c] < laws[c].p.mu_s;
    every_cell_static = every_cell_static && d.is_static[c];
  }
  if (every_cell_static) {
    result.outcome = Outcome::static_bed;
    full.u.setZero();
    d.I.setZero();
    d.shear_rate.setZero();
  }
  return d;
}

// Breakdown: faces whose inertial number went past the end of the dense law.
void find_breakdown(const FullSection& full, double phi_floor, Prediction& result) {
  if (result.outcome == Outcome::static_bed) return;
  double worst = 0.0;
  for (std::size_t i = 0; i < full.problem.faces().size(); ++i) {
    FaceFlux f = full.problem.flux(i, full.u.data());
    const LocalRheology& law = full.problem.face_law(full.problem.faces()[i]);
    if (!(f.I > law.I_floor)) continue;
    ++result.breakdown.faces;
    double excess = f.I / law.I_floor;
    if (excess > worst) {
      worst = excess;
      auto& b = result.breakdown;
      b.y = full.problem.faces()[i].y;
      b.z = full.problem.faces()[i].z;
      b.stress_ratio = f.stress_ratio;
      b.mu_m = law.p.mu_m;
      b.inertial_number = f.I;
      b.I_floor = law.I_floor;
    }
  }
  if (result.breakdown.faces > 0) {
    result.outcome = Outcome::local_model_breakdown;
    auto& b = result.breakdown;
    b.text = "local model breaks down: the flow demands a stress ratio " + number(b.stress_ratio) + " at y = " +
             number(b.y) + ", z = " + number(b.z) + " (μm(q6) = " + number(b.mu_m) + "), I = " +
             number(b.inertial_number) + " beyond I = " + number(b.I_floor) +
             " where φ(I) falls to phi_floor = " + number(phi_floor) + ", on " + std::to_string(b.faces) + " faces";
  }
}

// The walls' slip and traction per row, and the forces per unit length downslope on the layer:
// gravity ∫∫ ρp φ g sin β, the base's and the walls' (their balance is the steady state's check).
struct WallProfiles {
  Eigen::VectorXd left_slip, right_slip, left_stress, right_stress, pressure;
};

WallProfiles walls_and_forces(const FullSection& full, const Physics& p, Prediction& result) {
  const auto& g = full.problem.grid();
  const int ny = g.ny(), nz = g.nz();
  WallProfiles w{Eigen::VectorXd::Zero(ny), Eigen::VectorXd::Zero(ny), Eigen::VectorXd::Zero(ny),
                 Eigen::VectorXd::Zero(ny), Eigen::VectorXd(ny)};
  for (int j = 0; j < ny; ++j) {
    int cl = g.index(j, 0), cr = g.index(j, nz - 1);
    w.pressure[j] = 0.5 * (full.problem.pressure().at_cells[cl] + full.problem.pressure().at_cells[cr]);
    if (p.wall != SideCondition::no_slip) {
      w.left_slip[j] = full.u[cl];
      w.right_slip[j] = full.u[cr];
    }
    if (p.wall == SideCondition::coulomb) {
      w.left_stress[j] = full.problem.coulomb_stress(cl, full.u.data());
      w.right_stress[j] = full.problem.coulomb_stress(cr, full.u.data());
    }
  }
  for (std::size_t i = 0; i < full.problem.faces().size(); ++i) {
    const ViscousFace& f = full.problem.faces()[i];
    if (f.lower >= 0 && f.upper >= 0) continue;
    double tau = full.problem.flux(i, full.u.data()).tau;
    if (f.y_face >= 0) {
      result.base_force += tau * f.area;  // base: the cell above receives −τ A
    } else {
      int j = 0;
      while (j < ny - 1 && g.y[j] < f.y) ++j;
      if (f.upper >= 0) w.left_stress[j] = tau;  // west no-slip wall
      else w.right_stress[j] = -tau;             // east no-slip wall
    }
  }
  for (int j = 0; j < ny; ++j) result.wall_force += (w.left_stress[j] + w.right_stress[j]) * g.dy(j);
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < nz; ++k)
      result.gravity_force += p.rho_p * full.phi[g.index(j, k)] * p.g_sin * g.dy(j) * g.dz(k);
  result.max_wall_slip = std::max(w.left_slip.cwiseAbs().maxCoeff(), w.right_slip.cwiseAbs().maxCoeff());
  return w;
}

// The centre line (the middle column, or the two beside the centre for even nz): surface
// velocity and the top of the fixed bed; and the flow rate Q = ∫∫ φ u dy dz.
void centre_line_and_flow_rate(const FullSection& full, const std::vector<bool>& is_static, Prediction& result) {
  const auto& g = full.problem.grid();
  const int ny = g.ny(), nz = g.nz();
  std::vector<int> centre = nz % 2 ? std::vector<int>{nz / 2} : std::vector<int>{nz / 2 - 1, nz / 2};
  for (int k : centre) result.surface_centre_velocity += full.u[g.index(ny - 1, k)] / static_cast<double>(centre.size());
  for (int j = 0; j < ny; ++j) {
    bool bed = true;
    for (int k : centre) bed = bed && is_static[g.index(j, k)];
    if (!bed) break;
    result.fixed_bed_height = g.y_faces[j + 1];
  }
  for (int c = 0; c < ny * nz; ++c) {
    int j = c / nz, k = c % nz;
    result.flow_rate += full.phi[c] * full.u[c] * g.dy(j) * g.dz(k);  // ∫∫ φ u dy dz
  }
}

// The field file (docs/formats.md "Field (HDF5)"): maps, wall profiles, attributes and notes.
void write_field(const SteadySolve& s, const FullSection& full, const CellDiagnostics& d, const WallProfiles& w,
                 Prediction& result) {
  const auto& g = full.problem.grid();
  const int ny = g.ny(), nz = g.nz();
  io::Field& field = result.field;
  field.scene = s.scene;
  field.y = g.y;
  field.z = g.z;
  auto as_map = [&](const Eigen::VectorXd& v) {
    io::SectionMap m(ny, nz);
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) m(j, k) = v[g.index(j, k)];
    return m;
  };
  Eigen::VectorXd bed_map(ny * nz);
  for (int c = 0; c < ny * nz; ++c) bed_map[c] = d.is_static[c] ? 1.0 : 0.0;
  field.maps["vx"] = as_map(full.u);
  field.maps["phi"] = as_map(full.phi);
  field.maps["pressure"] = as_map(full.problem.pressure().at_cells);
  field.maps["inertial_number"] = as_map(d.I);
  field.maps["mu"] = as_map(d.stress_ratio);
  field.maps["q6"] = s.section.q6;
  if (full.fluidity.size()) field.maps["fluidity"] = as_map(full.fluidity);
  field.maps["shear_rate"] = as_map(d.shear_rate);
  field.maps["fixed_bed"] = as_map(bed_map);
  field.wall["left_slip"] = w.left_slip;
  field.wall["right_slip"] = w.right_slip;
  field.wall["left_stress"] = w.left_stress;
  field.wall["right_stress"] = w.right_stress;
  field.wall["pressure"] = w.pressure;
  auto& a = field.attributes;
  a["height"] = s.H;
  a["flow_rate"] = result.flow_rate;
  a["surface_centre_velocity"] = result.surface_centre_velocity;
  a["fixed_bed_height"] = result.fixed_bed_height;
  a["max_wall_slip"] = result.max_wall_slip;
  a["regularisation"] = result.regularisation;
  a["regularisation_flow_rate_change"] = result.regularisation_flow_rate_change;
  a["gravity_force"] = result.gravity_force;
  a["base_force"] = result.base_force;
  a["wall_force"] = result.wall_force;
  a["newton_iterations"] = static_cast<double>(result.stats.newton_iterations);
  a["jacobian_evaluations"] = static_cast<double>(result.stats.jacobian_evaluations);
  a["residual_evaluations"] = static_cast<double>(result.stats.residual_evaluations);
  a["time_steps"] = static_cast<double>(result.stats.time_steps);
  a["continuation_steps"] = result.stats.continuation_steps;
  a["phi_iterations"] = result.stats.phi_iterations;
  a["nonlocal_iterations"] = result.nonlocal_iterations;
  a["nonlocal_amplitude"] = result.nonlocal_amplitude;
  if (std::isfinite(result.nonlocal_amplitude_ordered)) a["nonlocal_amplitude_ordered"] = result.nonlocal_amplitude_ordered;
  if (result.outcome == Outcome::local_model_breakdown) {
    a["breakdown_faces"] = result.breakdown.faces;
    a["breakdown_y"] = result.breakdown.y;
    a["breakdown_z"] = result.breakdown.z;
    a["breakdown_stress_ratio"] = result.breakdown.stress_ratio;
    a["breakdown_mu_m"] = result.breakdown.mu_m;
    a["breakdown_inertial_number"] = result.breakdown.inertial_number;
  }
  auto& notes = field.notes;
  notes["outcome"] = outcome_name(result.outcome);
  if (result.outcome == Outcome::local_model_breakdown)
    notes["outcome_detail"] = result.breakdown.text + "; the field is the well-posed extension (phi floor, μ(I) continued linearly)";
  notes["method"] = result.stats.method.empty() ? "none" : result.stats.method;
  notes["reduction"] = name_of(result.reduction);
  if (!result.regularisation_limited_by.empty()) notes["regularisation_limited_by"] = result.regularisation_limited_by;
  notes["rheology"] = io::name_of(s.scene.continuum.rheology);
  notes["q6_source"] = s.q6.kind == Q6Kind::closure ? "closure" : s.q6.source;
  if (s.q6.kind == Q6Kind::closure) notes["q6_closure"] = s.q6.source;
  notes["height_source"] = s.height_from_count ? "particle count (mass balance)" : "[continuum] height";
  notes["wall_law"] = io::name_of(s.scene.continuum.wall_law);
  notes["flow_rate_definition"] = "integral of phi * vx over the cross-section";
}

// The local steady state of a scene and what the prediction has learnt on the way to it: where
// every prediction starts, the nonlocal one relaxing from it.
struct LocalSteadyState {
  SteadySolve s;
  Prediction result;
  ContinuationOptions copt;
  double run_time_seconds = 0.0;
};

LocalSteadyState solve_local(const io::Scene& scene, const fitting::Rheology& rheology, const Q6Source& q6,
                             const PredictionOptions& options, const WarmStart* warm = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  const auto& cs = scene.continuum;
  const double particle_volume =
      total_particle_volume(scene.particles.count, scene.particles.diameter, scene.particles.polydispersity);
  const Physics p = physics_of(scene);
  const double H = warm ? warm->H : initial_height(scene, rheology, particle_volume);
  SectionLaws section = section_laws(scene, p, rheology, q6, H);
  require_steady_state_possible(p, section);
  if (cs.wall_law == io::WallLaw::lateral_stress && !rheology.lateral_stress_ratio)
    throw Error(scene.source + ": [continuum] wall_law = \"lateral_stress\" needs a rheology with the lateral stress "
                "ratio (the rheology file's wall_lateral_stress section)",
                ErrorKind::bad_input);

  // Set up: the problem the scene needs (1D, half or full width) and the Bagnold guess; a warm
  // start only where it was solved on the same reduced problem.
  Prediction result;
  result.reduction = reduction_for(p, section.q6, options.reduce);
  if (warm && warm->reduction != result.reduction) warm = nullptr;
  MomentumBalance reduced = build_reduced(result.reduction, p, scene, H, section.laws);
  LocalSteadyState local{SteadySolve{scene, rheology, q6, p, result.reduction, !cs.height.has_value(), particle_volume,
                                     H, std::move(section), std::move(reduced), {}, {}, {}, {}, {}},
                         {}, {}};
  SteadySolve& s = local.s;
  bagnold_guess(s.reduced, p, s.u, s.phi);

  // Solve: at rest, or the steady flow by continuation and the mass balance.
  if (everywhere_at_rest(p, s.section)) {
    solve_at_rest(s);
    result.outcome = Outcome::static_bed;
  } else {
    local.copt.method = cs.method;
    local.copt.tolerance = cs.tolerance;
    local.copt.regularisation = cs.regularisation;
    local.copt.progress = options.progress;
    const ContinuationResult cr = solve_flowing(s, local.copt, warm);
    result.stats = cr.stats;
    result.regularisation = cr.epsilon;
    result.regularisation_flow_rate_change = cr.flow_rate_change;
    result.regularisation_limited_by = cr.regularisation_limited_by;
  }
  local.result = std::move(result);
  local.run_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return local;
}

// The nonlocal rheology from the local steady state, at its height (nonlocal_fluidity.hpp); a
// static bed stays static (no cell flows, g = 0), and so does a layer whose dynamic-form fluidity
// falls to its rest state (below the stopping height).
void relax_to_nonlocal(SteadySolve& s, const ContinuationOptions& copt, Prediction& result) {
  const io::ContinuumSpec& cs = s.scene.continuum;
  const NonlocalModel model{cs.nonlocal_amplitude.value_or(fitting::kGlassBeadAmplitude), cs.nonlocal_amplitude_ordered,
                            &s.rheology, cs.nonlocal_form, cs.fluidity_base};
  result.nonlocal_amplitude = model.amplitude;
  result.nonlocal_amplitude_ordered = model.ordered_amplitude.value_or(NAN);
  if (result.outcome == Outcome::static_bed) return;
  const NonlocalResult nonlocal = cs.nonlocal_solver == io::NonlocalSolver::newton
                                      ? solve_nonlocal_newton(s.reduced, s.u, model, copt, result.stats)
                                      : relax_to_nonlocal(s.reduced, s.u, model, copt, result.stats);
  result.nonlocal_iterations = nonlocal.iterations;
  if (nonlocal.stopped) {  // at rest: the diagnostics of u = 0 need no fluidity
    s.u.setZero();
    result.outcome = Outcome::static_bed;
    return;
  }
  s.fluidity = nonlocal.fluidity;
  s.excess_fluidity = nonlocal.excess;
}

// Diagnose on the full grid, then write the field.
void finish(const SteadySolve& s, Prediction& result) {
  FullSection full = on_full_grid(s);
  const CellDiagnostics diagnostics = cell_diagnostics(full, s.section.laws, result);
  find_breakdown(full, s.scene.continuum.phi_floor, result);
  const WallProfiles walls = walls_and_forces(full, s.p, result);
  centre_line_and_flow_rate(full, diagnostics.is_static, result);
  result.height = s.H;
  write_field(s, full, diagnostics, walls, result);
}

void record_run_time(double seconds, Prediction& result) {
  result.run_time_seconds = seconds;
  result.field.attributes["run_time_seconds"] = seconds;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

double sliding_wall_friction(const Prediction& p) {
  const io::Field& f = p.field;
  if (!f.wall.count("left_slip") || !f.wall.count("pressure")) return NAN;
  const Eigen::VectorXd& wall_pressure = f.wall.at("pressure");
  double stress = 0.0, pressure = 0.0;
  for (const char* side : {"left", "right"}) {
    const Eigen::VectorXd& slip = f.wall.at(std::string(side) + "_slip");
    const Eigen::VectorXd& tau = f.wall.at(std::string(side) + "_stress");
    for (Eigen::Index j = 0; j < slip.size(); ++j)
      if (slip[j] > 100.0 * p.regularisation) stress += std::abs(tau[j]), pressure += wall_pressure[j];
  }
  return pressure > 0.0 ? stress / pressure : NAN;
}

const char* outcome_name(Outcome outcome) {
  switch (outcome) {
    case Outcome::flowing: return "flowing";
    case Outcome::static_bed: return "static_bed";
    case Outcome::local_model_breakdown: return "local_model_breakdown";
  }
  return "unknown";
}

const char* name_of(Reduction reduction) {
  switch (reduction) {
    case Reduction::one_d: return "1d";
    case Reduction::half_width: return "half_width";
    case Reduction::full_width: return "full_width";
  }
  return "unknown";
}

namespace {

// The steady state for one q6 source, local or nonlocal as the scene asks, and its local steady
// state as a warm start for another solve of the scene (none where it is at rest).
struct SolvedForOrder {
  Prediction prediction;
  std::optional<WarmStart> warm;
};

SolvedForOrder solve_for_order(const io::Scene& scene, const fitting::Rheology& rheology, const Q6Source& q6,
                               const PredictionOptions& options, const WarmStart* warm = nullptr) {
  LocalSteadyState local = solve_local(scene, rheology, q6, options, warm);
  Prediction& result = local.result;
  std::optional<WarmStart> solved;
  if (result.outcome != Outcome::static_bed)
    solved = WarmStart{local.s.reduction,    local.s.H,
                       local.s.u,            local.s.reduced.phi(),
                       result.regularisation, result.regularisation_flow_rate_change,
                       result.regularisation_limited_by, local.s.wall_rows};
  if (scene.continuum.rheology == io::RheologyModel::nonlocal)
    relax_to_nonlocal(local.s, local.copt, result);
  finish(local.s, result);
  return {std::move(result), std::move(solved)};
}

// The flow's cell stress ratios /field/mu as cell values, tan β where a cell carries no stress
// (P = 0).
Eigen::VectorXd stress_ratio_cells(const io::Field& field, double tan_beta) {
  const io::SectionMap& mu = field.maps.at("mu");
  Eigen::VectorXd cells(mu.size());
  for (Eigen::Index j = 0; j < mu.rows(); ++j)
    for (Eigen::Index k = 0; k < mu.cols(); ++k)
      cells[j * mu.cols() + k] = std::isfinite(mu(j, k)) ? mu(j, k) : tan_beta;
  return cells;
}

io::SectionMap as_section_map(const Eigen::VectorXd& cells, Eigen::Index ny, Eigen::Index nz) {
  io::SectionMap m(ny, nz);
  for (Eigen::Index j = 0; j < ny; ++j)
    for (Eigen::Index k = 0; k < nz; ++k) m(j, k) = cells[j * nz + k];
  return m;
}

// The uniform stress ratio the coupled solve starts from ([continuum] order_start): tan β, the
// stress ratio of a channel whose walls carry no shear; 0, where the closure's source is q_o; or
// 10, a stress ratio no dense flow reaches, where it is q_d.
double starting_stress_ratio(io::OrderStart start, double tan_beta) {
  switch (start) {
    case io::OrderStart::flow: return tan_beta;
    case io::OrderStart::ordered: return 0.0;
    case io::OrderStart::disordered: return 10.0;
  }
  return tan_beta;
}

// The order field of the stress_ratio closure and the flow, solved together (docs/numerics.md
// "The order field"). The fixed point is μ_c = G(μ_c): G solves the whole prediction with the
// closure's order field of μ_c and returns the flow's own cell stress ratios. The first pass takes
// a uniform μ_c (starting_stress_ratio), or the options' initial map; the later ones iterate G,
// Anderson-accelerated (anderson_acceleration.hpp), each flow solve warm-started from the last
// one's state. A pass is the answer when its order field is the closure's field of its own flow,
//   max |q6(G(μ_c)) − q6(μ_c)| ≤ kOrderTolerance over the cells,
// and its flow rate is within kOrderFlowRateTolerance (relative) of the last pass's; after
// kMaxOrderPasses passes without that it is an Error. An accelerated μ_c the flow solve cannot
// take is replaced by the plain G of the last pass, with the history cleared.
constexpr int kMaxOrderPasses = 200, kOrderAccelerationDepth = 4;
constexpr double kOrderTolerance = 1e-3, kOrderFlowRateTolerance = 1e-4;

Prediction predict_with_order_on_the_flow(const io::Scene& scene, const fitting::Rheology& rheology, Q6Source q6,
                                          const PredictionOptions& options) {
  const double tan_beta = std::tan(io::inclination_rad(scene.channel));
  const auto& cs = scene.continuum;
  const Eigen::Index ny = static_cast<Eigen::Index>(cs.ny), nz = static_cast<Eigen::Index>(cs.nz);
  q6.stress_ratio = options.initial_stress_ratio
                       ? *options.initial_stress_ratio
                       : StressRatioMap{starting_stress_ratio(cs.order_start, tan_beta), {}, {}, {}};
  SolvedForOrder last = solve_for_order(scene, rheology, q6, options);
  last.prediction.order_passes = 1;
  AndersonAcceleration acceleration(kOrderAccelerationDepth, 1.0);
  Eigen::VectorXd plain = stress_ratio_cells(last.prediction.field, tan_beta), input = plain;
  double change = std::numeric_limits<double>::infinity(), rate_change = change;
  for (int pass = 2; pass <= kMaxOrderPasses; ++pass) {
    const io::Field& previous = last.prediction.field;
    q6.stress_ratio = StressRatioMap{tan_beta, previous.y, previous.z, as_section_map(input, ny, nz)};
    SolvedForOrder next;
    try {
      next = solve_for_order(scene, rheology, q6, options, last.warm ? &*last.warm : nullptr);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::no_solution || !acceleration.restart()) throw;
      input = plain;
      continue;
    }
    next.prediction.order_passes = pass;
    // The closure's field of this pass's own flow, on its grid, against the field it was solved with.
    const Eigen::VectorXd output = stress_ratio_cells(next.prediction.field, tan_beta);
    const CrossSectionGrid grid = make_grid(static_cast<int>(ny), static_cast<int>(nz), next.prediction.height,
                                            -0.5 * scene.channel.width, 0.5 * scene.channel.width, cs.stretching,
                                            true, true);
    const io::SectionMap own = order_field(grid, q6.closure, q6.wall_friction, output);
    change = (own - next.prediction.field.maps.at("q6")).cwiseAbs().maxCoeff();
    rate_change = std::abs(next.prediction.flow_rate - last.prediction.flow_rate) /
                  std::max(std::abs(next.prediction.flow_rate), 1e-300);
    last = std::move(next);
    if (change <= kOrderTolerance && rate_change <= kOrderFlowRateTolerance) return std::move(last.prediction);
    plain = output;
    input = acceleration.next(input, output - input).cwiseMax(0.0);  // a stress ratio is not negative
  }
  throw Error(scene.source + ": the order field of the closure and the flow did not settle in " +
                  std::to_string(kMaxOrderPasses) + " passes (q6 still differed from its own flow's by " +
                  number(change) + ", the flow rate changed by " + number(rate_change) + " relative)",
              ErrorKind::no_solution);
}

}  // namespace

StressRatioMap stress_ratio_of(const io::Field& field, double tan_beta) {
  const io::SectionMap& mu = field.maps.at("mu");
  return {tan_beta, field.y, field.z, as_section_map(stress_ratio_cells(field, tan_beta), mu.rows(), mu.cols())};
}

Prediction predict(const io::Scene& scene, const fitting::Rheology& rheology, const Q6Source& q6,
                   const PredictionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Prediction result = orders_on_the_flow(q6) ? predict_with_order_on_the_flow(scene, rheology, q6, options)
                                             : solve_for_order(scene, rheology, q6, options).prediction;
  result.field.attributes["order_passes"] = result.order_passes;
  record_run_time(seconds_since(start), result);
  return result;
}

// The inputs are owned here so that the local state's references stay valid.
struct NonlocalPredictions::Inputs {
  io::Scene scene;
  fitting::Rheology rheology;
  Q6Source q6;
  std::optional<LocalSteadyState> local;
};

NonlocalPredictions::NonlocalPredictions(const io::Scene& scene, const fitting::Rheology& rheology,
                                         const Q6Source& q6)
    : inputs_(std::make_shared<Inputs>(Inputs{scene, rheology, q6, std::nullopt})) {
  inputs_->scene.continuum.rheology = io::RheologyModel::nonlocal;
  inputs_->local.emplace(solve_local(inputs_->scene, inputs_->rheology, inputs_->q6, {}));
}

Prediction NonlocalPredictions::at(double amplitude, std::optional<double> ordered_amplitude) const {
  const auto start = std::chrono::steady_clock::now();
  io::Scene scene = inputs_->scene;
  scene.continuum.nonlocal_amplitude = amplitude;
  scene.continuum.nonlocal_amplitude_ordered = ordered_amplitude;
  const LocalSteadyState& local = *inputs_->local;
  SteadySolve s{scene,         local.s.rheology, local.s.q6, local.s.p,       local.s.reduction, local.s.height_from_count,
                local.s.particle_volume, local.s.H, local.s.section, local.s.reduced, local.s.u, local.s.phi, {}, {},
                local.s.wall_rows};
  Prediction result = local.result;
  relax_to_nonlocal(s, local.copt, result);
  finish(s, result);
  record_run_time(local.run_time_seconds + seconds_since(start), result);
  return result;
}

}  // namespace granflow::continuum
