#include "granflow/continuum/prediction.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "granflow/continuum/continuation.hpp"
#include "granflow/continuum/height_from_particle_count.hpp"
#include "granflow/continuum/momentum_balance.hpp"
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
  const std::string& w = scene.continuum.wall_condition;
  p.wall = w == "no_slip" ? SideCondition::no_slip
           : w == "frictionless" || p.mu_w == 0.0 ? SideCondition::frictionless
                                                   : SideCondition::coulomb;
  return p;
}

// Which reduced problem the scene allows (see prediction.hpp).
std::string reduction_for(const Physics& p, const io::SectionMap& q6, bool allowed) {
  if (!allowed) return "full_width";
  const int nz = static_cast<int>(q6.cols());
  bool z_independent = p.wall == SideCondition::frictionless;
  for (int j = 0; j < q6.rows() && z_independent; ++j)
    for (int k = 1; k < nz; ++k) z_independent = z_independent && q6(j, k) == q6(j, 0);
  if (z_independent) return "1d";
  bool symmetric = nz % 2 == 0;
  for (int j = 0; j < q6.rows() && symmetric; ++j)
    for (int k = 0; k < nz / 2; ++k) symmetric = symmetric && std::abs(q6(j, k) - q6(j, nz - 1 - k)) <= 1e-12;
  return symmetric ? "half_width" : "full_width";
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

// The solved problem: its grid, its sides, and the laws of the full-grid columns it stands for.
MomentumBalance build_reduced(const std::string& reduction, const Physics& p, const io::Scene& scene, double H,
                      const std::vector<LocalRheology>& full_laws) {
  const int ny = static_cast<int>(scene.continuum.ny), nz = static_cast<int>(scene.continuum.nz);
  const double s = scene.continuum.stretching;
  std::vector<int> columns;
  CrossSectionGrid grid;
  SideCondition west = p.wall, east = p.wall;
  if (reduction == "1d") {
    grid = make_grid(ny, 1, H, -0.5 * p.width, 0.5 * p.width, s, false, false);
    columns = {0};
    west = east = SideCondition::frictionless;
  } else if (reduction == "half_width") {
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

}  // namespace

const char* outcome_name(Outcome outcome) {
  switch (outcome) {
    case Outcome::flowing: return "flowing";
    case Outcome::static_bed: return "static_bed";
    case Outcome::local_model_breakdown: return "local_model_breakdown";
  }
  return "unknown";
}

Prediction predict(const io::Scene& scene, const fitting::Rheology& rheology, const Q6Source& q6,
                   const PredictionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Physics p = physics_of(scene);
  const auto& cs = scene.continuum;
  const int ny = static_cast<int>(cs.ny), nz = static_cast<int>(cs.nz);
  const double tan_beta = std::tan(p.beta);

  // H: given, or a first estimate from the particle volume at the mean φmax.
  const bool height_from_count = !cs.height.has_value();
  const double particle_volume =
      total_particle_volume(scene.particles.count, scene.particles.diameter, scene.particles.polydispersity);
  double H = height_from_count
                 ? height_for_volume(particle_volume, p.length, p.width,
                                     0.5 * (rheology.disordered.phi_max + rheology.ordered.phi_max))
                 : *cs.height;

  auto laws_at = [&](double height, io::SectionMap& q6_full, CrossSectionGrid& full_grid) {
    full_grid = make_grid(ny, nz, height, -0.5 * p.width, 0.5 * p.width, cs.stretching, true, true);
    q6_full = q6_on_grid(q6, full_grid);
    std::vector<LocalRheology> laws;
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        LocalRheology law = LocalRheology::at(rheology, q6_full(j, k), cs.phi_floor);
        const auto& lp = law.p;
        if (!(lp.mu_m > lp.mu_s && lp.I0 > 0.0 && lp.b > 0.0 && lp.a >= 0.0 && lp.phi_max > cs.phi_floor))
          throw Error(q6.source + ": q6 = " + number(q6_full(j, k)) +
                          " gives a rheology without μm > μs > 0, I0 > 0, b > 0, φmax > phi_floor (extrapolated too far)",
                      ErrorKind::bad_input);
        laws.push_back(law);
      }
    return laws;
  };
  io::SectionMap q6_full;
  CrossSectionGrid full_grid;
  std::vector<LocalRheology> full_laws = laws_at(H, q6_full, full_grid);

  double mu_s_min = HUGE_VAL, mu_m_max = 0.0;
  for (const auto& law : full_laws) {
    mu_s_min = std::min(mu_s_min, law.p.mu_s);
    mu_m_max = std::max(mu_m_max, law.p.mu_m);
  }
  // No steady state: at the free surface P → 0, the walls carry nothing, and a layer whose stress
  // ratio tan β is at least μm everywhere accelerates.
  if (tan_beta >= mu_m_max)
    throw Error("no steady state: tan β = " + number(tan_beta) + " ≥ μm = " + number(mu_m_max) +
                    " everywhere, and the walls cannot hold the surface layer (P → 0 there): the flow accelerates",
                ErrorKind::no_solution);

  Prediction result;
  result.reduction = reduction_for(p, q6_full, options.reduce);
  const bool all_static = tan_beta <= mu_s_min || p.g_sin == 0.0;

  ContinuationOptions copt;
  copt.method = cs.method;
  copt.tolerance = cs.tolerance;
  copt.regularisation = cs.regularisation;
  copt.progress = options.progress;

  MomentumBalance reduced = build_reduced(result.reduction, p, scene, H, full_laws);
  Eigen::VectorXd u, phi;
  bagnold_guess(reduced, p, u, phi);
  if (all_static) {
    // gravity cannot overcome μs anywhere: rest, φ = φ(0) = φmax, lithostatic P
    u.setZero();
    for (int c = 0; c < reduced.size(); ++c) phi[c] = reduced.spec().cell_laws[c].phi(0.0);
    reduced.set_phi(phi);
    if (height_from_count) {
      double v = full_width_volume(reduced, p.width);
      H *= particle_volume / (p.length * v);
      full_laws = laws_at(H, q6_full, full_grid);
      reduced = build_reduced(result.reduction, p, scene, H, full_laws);
      reduced.set_phi(phi);
    }
    result.outcome = Outcome::static_bed;
  } else {
    reduced.set_phi(phi);
    // The height iteration rebuilds `reduced` in place on the same grid and walls, hence with the
    // same Jacobian pattern: one KINSOL set-up (and KLU analysis) serves every solve.
    std::unique_ptr<KinsolSteadySolver> newton;
    ContinuationResult cr = solve_with_continuation(reduced, u, copt, &newton);
    // Mass balance: H ← H V_particles / (Lx ∫∫ φ), re-solved at the final regularisation.
    for (int iteration = 0; height_from_count; ++iteration) {
      double v = full_width_volume(reduced, p.width);
      double H_new = H * particle_volume / (p.length * v);
      if (std::abs(H_new - H) <= 1e-12 * H) break;
      if (iteration == 50)
        throw Error("no steady state found: the height from the particle count did not settle", ErrorKind::no_solution);
      Eigen::VectorXd phi_kept = reduced.phi();
      u *= std::pow(H_new / H, 1.5);  // the Bagnold scaling of the velocity with depth
      H = H_new;
      full_laws = laws_at(H, q6_full, full_grid);
      reduced = build_reduced(result.reduction, p, scene, H, full_laws);
      reduced.set_phi(phi_kept);
      reduced.set_regularisation(cr.epsilon, cr.epsilon * p.d);
      // Newton from the last height's state at the final ε; where it does not reach the new
      // height's, the continuation runs again from that state (with its step control).
      const Eigen::VectorXd u_start = u;
      try {
        solve_level(reduced, u, newton_first(copt), cr.stats, &newton);
      } catch (const Error& e) {
        if (e.kind() != ErrorKind::no_solution) throw;
        u = u_start;
        reduced.set_phi(phi_kept);
        const SolverStats so_far = cr.stats;
        cr = solve_with_continuation(reduced, u, copt, &newton);
        SolverStats total = so_far;
        cr.stats = total += cr.stats;
      }
    }
    result.stats = cr.stats;
    result.regularisation = cr.epsilon;
    result.regularisation_flow_rate_change = cr.flow_rate_change;
    result.regularisation_limited_by = cr.regularisation_limited_by;
  }

  // The full grid: map the solved columns back, then every diagnostic on the full problem.
  const MomentumBalance& solved = reduced;
  Eigen::VectorXd u_full(ny * nz), phi_full(ny * nz);
  for (int j = 0; j < ny; ++j) {
    for (int k = 0; k < nz; ++k) {
      int source;
      if (result.reduction == "1d") source = 0;
      else if (result.reduction == "half_width") source = k >= nz / 2 ? k - nz / 2 : nz / 2 - 1 - k;
      else source = k;
      u_full[j * nz + k] = u[solved.grid().index(j, source)];
      phi_full[j * nz + k] = solved.phi()[solved.grid().index(j, source)];
    }
  }
  MomentumBalance full(spec_for(p, full_grid, p.wall, p.wall, full_laws));
  full.set_phi(phi_full);
  full.set_regularisation(std::max(solved.epsilon(), 1e-300), std::max(solved.slip_delta(), 1e-300));

  Eigen::VectorXd I = full.cell_mean(u_full.data(), &FaceFlux::I);
  Eigen::VectorXd shear_rate = full.cell_mean(u_full.data(), &FaceFlux::shear_rate);
  Eigen::VectorXd stress_ratio = full.cell_mean(u_full.data(), &FaceFlux::stress_ratio);
  std::vector<bool> is_static(ny * nz);
  bool every_cell_static = true;
  for (int c = 0; c < ny * nz; ++c) {
    is_static[c] = result.outcome == Outcome::static_bed || stress_ratio[c] < full_laws[c].p.mu_s;
    every_cell_static = every_cell_static && is_static[c];
  }
  if (every_cell_static) {
    result.outcome = Outcome::static_bed;
    u_full.setZero();
    I.setZero();
    shear_rate.setZero();
  }

  // Breakdown: faces whose inertial number went past the end of the dense law.
  if (result.outcome != Outcome::static_bed) {
    double worst = 0.0;
    for (std::size_t i = 0; i < full.faces().size(); ++i) {
      FaceFlux f = full.flux(i, u_full.data());
      const LocalRheology& law = full.face_law(full.faces()[i]);
      if (!(f.I > law.I_floor)) continue;
      ++result.breakdown.faces;
      double excess = f.I / law.I_floor;
      if (excess > worst) {
        worst = excess;
        auto& b = result.breakdown;
        b.y = full.faces()[i].y;
        b.z = full.faces()[i].z;
        b.stress_ratio = f.stress_ratio;
        b.mu_m = law.p.mu_m;
        b.inertial_number = f.I;
        b.I_floor = law.I_floor;
      }
    }
    if (result.breakdown.faces > 0) {
      result.outcome = Outcome::local_model_breakdown;
      auto& b = result.breakdown;
      b.text = "local model breaks down: the flow demands a stress ratio " + number(b.stress_ratio) +
               " at y = " + number(b.y) + ", z = " + number(b.z) + " (μm(q6) = " + number(b.mu_m) + "), I = " +
               number(b.inertial_number) + " beyond I = " + number(b.I_floor) + " where φ(I) falls to phi_floor = " +
               number(cs.phi_floor) + ", on " + std::to_string(b.faces) + " faces";
    }
  }

  // Forces per unit length downslope and the walls.
  const auto& g = full.grid();
  Eigen::VectorXd left_slip = Eigen::VectorXd::Zero(ny), right_slip = Eigen::VectorXd::Zero(ny);
  Eigen::VectorXd left_stress = Eigen::VectorXd::Zero(ny), right_stress = Eigen::VectorXd::Zero(ny);
  Eigen::VectorXd wall_pressure(ny);
  for (int j = 0; j < ny; ++j) {
    int cl = g.index(j, 0), cr = g.index(j, nz - 1);
    wall_pressure[j] = 0.5 * (full.pressure().at_cells[cl] + full.pressure().at_cells[cr]);
    if (p.wall != SideCondition::no_slip) {
      left_slip[j] = u_full[cl];
      right_slip[j] = u_full[cr];
    }
    if (p.wall == SideCondition::coulomb) {
      left_stress[j] = full.coulomb_stress(cl, u_full.data());
      right_stress[j] = full.coulomb_stress(cr, u_full.data());
    }
  }
  for (std::size_t i = 0; i < full.faces().size(); ++i) {
    const ViscousFace& f = full.faces()[i];
    if (f.lower >= 0 && f.upper >= 0) continue;
    double tau = full.flux(i, u_full.data()).tau;
    if (f.y_face >= 0) {
      result.base_force += tau * f.area;  // base: the cell above receives −τ A
    } else {
      int j = 0;
      while (j < ny - 1 && g.y[j] < f.y) ++j;
      if (f.upper >= 0) left_stress[j] = tau;  // west no-slip wall
      else right_stress[j] = -tau;             // east no-slip wall
    }
  }
  for (int j = 0; j < ny; ++j) result.wall_force += (left_stress[j] + right_stress[j]) * g.dy(j);
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < nz; ++k)
      result.gravity_force += p.rho_p * phi_full[g.index(j, k)] * p.g_sin * g.dy(j) * g.dz(k);
  result.max_wall_slip = std::max(left_slip.cwiseAbs().maxCoeff(), right_slip.cwiseAbs().maxCoeff());

  // Centre line: the middle column, or the two beside the centre for even nz.
  std::vector<int> centre = nz % 2 ? std::vector<int>{nz / 2} : std::vector<int>{nz / 2 - 1, nz / 2};
  for (int k : centre) result.surface_centre_velocity += u_full[g.index(ny - 1, k)] / static_cast<double>(centre.size());
  for (int j = 0; j < ny; ++j) {
    bool bed = true;
    for (int k : centre) bed = bed && is_static[g.index(j, k)];
    if (!bed) break;
    result.fixed_bed_height = g.y_faces[j + 1];
  }
  result.height = H;
  for (int c = 0; c < ny * nz; ++c) {
    int j = c / nz, k = c % nz;
    result.flow_rate += phi_full[c] * u_full[c] * g.dy(j) * g.dz(k);  // ∫∫ φ u dy dz
  }

  // The field file.
  io::Field& field = result.field;
  field.scene = scene;
  field.y = g.y;
  field.z = g.z;
  auto as_map = [&](const Eigen::VectorXd& v) {
    io::SectionMap m(ny, nz);
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) m(j, k) = v[g.index(j, k)];
    return m;
  };
  Eigen::VectorXd mu_map = stress_ratio, bed_map(ny * nz);
  for (int c = 0; c < ny * nz; ++c) bed_map[c] = is_static[c] ? 1.0 : 0.0;
  field.maps["vx"] = as_map(u_full);
  field.maps["phi"] = as_map(phi_full);
  field.maps["pressure"] = as_map(full.pressure().at_cells);
  field.maps["inertial_number"] = as_map(I);
  field.maps["mu"] = as_map(mu_map);
  field.maps["q6"] = q6_full;
  field.maps["shear_rate"] = as_map(shear_rate);
  field.maps["fixed_bed"] = as_map(bed_map);
  field.wall["left_slip"] = left_slip;
  field.wall["right_slip"] = right_slip;
  field.wall["left_stress"] = left_stress;
  field.wall["right_stress"] = right_stress;
  field.wall["pressure"] = wall_pressure;
  auto& a = field.attributes;
  a["height"] = H;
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
  notes["reduction"] = result.reduction;
  if (!result.regularisation_limited_by.empty()) notes["regularisation_limited_by"] = result.regularisation_limited_by;
  notes["q6_source"] = q6.source;
  notes["height_source"] = height_from_count ? "particle count (mass balance)" : "[continuum] height";
  notes["flow_rate_definition"] = "integral of phi * vx over the cross-section";
  result.run_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  a["run_time_seconds"] = result.run_time_seconds;
  return result;
}

}  // namespace granflow::continuum
