#include "granflow/pipeline/order_closure_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>

#include "granflow/continuum/cross_section_grid.hpp"
#include "granflow/continuum/order_field.hpp"
#include "granflow/fitting/friction_measure.hpp"
#include "granflow/fitting/profile_data.hpp"
#include "granflow/io/error.hpp"

namespace granflow::pipeline {
namespace {

// The parameter block is always the seven of kOrderClosureParameters; a form with fewer holds the
// rest constant (a SubsetManifold).
constexpr int kParameters = int(fitting::kMaxOrderClosureParameters);

// One profile's map on its bin grid: the cells, and the bins with a measured q6 among them.
struct MapToFit {
  continuum::CrossSectionGrid grid;
  std::vector<int> cells;        // grid cells with a measured q6
  Eigen::VectorXd q6;            // the DEM's q6 there
  Eigen::VectorXd stress_ratio;  // at every cell: the DEM's μ_c (continuum measure), tan β where it has none
  double wall_friction = 0.0;    // the scene's μpw
};

MapToFit map_to_fit(const io::Profiles& profiles, const std::string& source, fitting::OrderClosureForm form) {
  if (!profiles.mean.count("q6")) throw Error(source + ": no q6 map to fit the order closure to");
  const io::SectionMap& q6 = profiles.field("q6");
  const io::SectionMap& phi = profiles.field("phi");
  const double dy = profiles.scene.measure.bin_dy, W = profiles.scene.channel.width;
  double H = 0.0;
  for (Eigen::Index k = 0; k < phi.cols(); ++k) H += fitting::free_surface_height(profiles.y, phi.col(k), dy);
  H /= double(phi.cols());
  Eigen::Index rows = 0;
  while (rows < profiles.y.size() && profiles.y[rows] < H) ++rows;
  if (rows == 0) throw Error(source + ": no bins below the free surface to fit the order closure to");

  MapToFit m;
  m.wall_friction = profiles.scene.channel.wall_friction;
  auto& g = m.grid;
  g.height = H;
  g.y = profiles.y.head(rows);
  g.z = profiles.z;
  g.y_faces.resize(rows + 1);
  g.y_faces[0] = 0.0;
  for (Eigen::Index j = 1; j < rows; ++j) g.y_faces[j] = 0.5 * (g.y[j - 1] + g.y[j]);
  g.y_faces[rows] = H;
  const Eigen::Index nz = g.z.size();
  g.z_faces.resize(nz + 1);
  g.z_faces[0] = -0.5 * W;
  for (Eigen::Index k = 1; k < nz; ++k) g.z_faces[k] = 0.5 * (g.z[k - 1] + g.z[k]);
  g.z_faces[nz] = 0.5 * W;

  std::vector<double> values;
  for (int j = 0; j < g.ny(); ++j)
    for (int k = 0; k < g.nz(); ++k)
      if (std::isfinite(q6(j, k))) m.cells.push_back(g.index(j, k)), values.push_back(q6(j, k));
  m.q6 = Eigen::Map<Eigen::VectorXd>(values.data(), Eigen::Index(values.size()));
  if (form == fitting::OrderClosureForm::stress_ratio) {
    const io::SectionMap mu_c = fitting::continuum_measure(profiles, source).mu;
    const double tan_beta = std::tan(io::inclination_rad(profiles.scene.channel));
    m.stress_ratio.resize(g.cells());
    for (int j = 0; j < g.ny(); ++j)
      for (int k = 0; k < g.nz(); ++k)
        m.stress_ratio[g.index(j, k)] = std::isfinite(mu_c(j, k)) ? mu_c(j, k) : tan_beta;
  }
  return m;
}

fitting::OrderClosure closure_of(fitting::OrderClosureForm form, const double* theta) {
  fitting::OrderClosure c;
  c.form = form;
  for (std::size_t i = 0; i < c.parameter_count(); ++i) c.*fitting::kOrderClosureMembers[i] = theta[i];
  return c;
}

// r_b and ∂r_b/∂θ for one map (see the header).
class MapResidual : public ceres::CostFunction {
 public:
  MapResidual(const MapToFit& map, fitting::OrderClosureForm form) : map_(map), form_(form) {
    set_num_residuals(static_cast<int>(map.cells.size()));
    mutable_parameter_block_sizes()->push_back(kParameters);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const fitting::OrderClosure closure = closure_of(form_, parameters[0]);
    if (!(closure.length(map_.wall_friction) > 0.0)) return false;
    if (closure.form == fitting::OrderClosureForm::stress_ratio && !(closure.stress_ratio_width > 0.0)) return false;
    const continuum::OrderFieldSolution q =
        continuum::order_field_with_derivatives(map_.grid, closure, map_.wall_friction, map_.stress_ratio);
    const std::size_t used = closure.parameter_count();
    for (std::size_t b = 0; b < map_.cells.size(); ++b) {
      const int c = map_.cells[b];
      residuals[b] = q.q6[c] - map_.q6[Eigen::Index(b)];
      if (jacobians && jacobians[0]) {
        double* row = jacobians[0] + kParameters * b;
        for (std::size_t i = 0; i < std::size_t(kParameters); ++i) row[i] = i < used ? q.derivative[i][c] : 0.0;
      }
    }
    return true;
  }

 private:
  const MapToFit& map_;
  fitting::OrderClosureForm form_;
};

// r and J of one map at θ.
void evaluate(const MapToFit& map, fitting::OrderClosureForm form, const double* theta, Eigen::VectorXd& r,
              Eigen::Matrix<double, Eigen::Dynamic, kParameters, Eigen::RowMajor>& J) {
  MapResidual residual(map, form);
  r.resize(Eigen::Index(map.cells.size()));
  J.resize(r.size(), kParameters);
  double* jacobians[] = {J.data()};
  const double* parameters[] = {theta};
  if (!residual.Evaluate(parameters, r.data(), jacobians))
    throw Error("order closure fit: the screening length or the stress-ratio width is not positive at the fitted "
                "parameters");
}

}  // namespace

OrderMapResiduals order_map_residuals(const io::Profiles& profiles, const std::string& source,
                                      const fitting::OrderClosure& closure) {
  const MapToFit map = map_to_fit(profiles, source, closure.form);
  std::array<double, kParameters> theta{};
  for (std::size_t i = 0; i < closure.parameter_count(); ++i) theta[i] = closure.*fitting::kOrderClosureMembers[i];
  Eigen::VectorXd r;
  Eigen::Matrix<double, Eigen::Dynamic, kParameters, Eigen::RowMajor> J;
  evaluate(map, closure.form, theta.data(), r, J);
  return {r, J.leftCols(Eigen::Index(closure.parameter_count()))};
}

OrderClosureFit fit_order_closure(const std::vector<const io::Profiles*>& profiles,
                                  const std::vector<std::string>& sources, fitting::OrderClosureForm form) {
  std::vector<MapToFit> maps;
  std::set<double> wall_frictions;
  for (std::size_t s = 0; s < profiles.size(); ++s) {
    maps.push_back(map_to_fit(*profiles[s], sources[s], form));
    wall_frictions.insert(maps.back().wall_friction);
  }
  if (maps.size() < 2 || wall_frictions.size() < 2)
    throw Error("order closure fit: needs profiles at two or more wall frictions (ℓ1 = dℓ/dμpw), got " +
                std::to_string(wall_frictions.size()));

  // Start: ordered walls, a disordered bulk, ℓ of a diameter growing by one per 0.05 of μpw; with
  // the stress_ratio form a partly ordered bulk below μ_c = 0.47 (the pooled bulk bins' threshold,
  // docs/findings.md), over 0.03 in μ_c.
  double theta[kParameters] = {0.05, 0.95, 1.0, 20.0, 0.6, 0.47, 0.03};
  const int used = int(closure_of(form, theta).parameter_count());
  ceres::Problem problem;
  for (const MapToFit& m : maps) problem.AddResidualBlock(new MapResidual(m, form), nullptr, theta);
  if (used < kParameters) {
    std::vector<int> held;
    for (int i = used; i < kParameters; ++i) held.push_back(i);
    problem.SetManifold(theta, new ceres::SubsetManifold(kParameters, held));
  }
  const double infinity = std::numeric_limits<double>::infinity();
  const double lower[kParameters] = {0.0, 0.0, 0.05, 0.0, 0.0, 0.05, 0.002};
  const double upper[kParameters] = {1.0, 1.0, infinity, infinity, 1.0, 2.0, 0.5};
  for (int i = 0; i < used; ++i) {
    problem.SetParameterLowerBound(theta, i, lower[i]);
    if (std::isfinite(upper[i])) problem.SetParameterUpperBound(theta, i, upper[i]);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-10;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (summary.termination_type != ceres::CONVERGENCE)
    throw Error("order closure fit did not converge: " + summary.message, ErrorKind::no_solution);

  OrderClosureFit fit;
  fit.closure = closure_of(form, theta);
  auto& out = fit.summary;

  // Residuals, the bread B and the meat Σ g gᵀ, over the free parameters.
  std::vector<int> free;
  for (int i = 0; i < used; ++i) {
    const double span = std::isfinite(upper[i]) ? upper[i] - lower[i] : std::max(1.0, std::abs(theta[i]));
    const bool at_bound = std::abs(theta[i] - lower[i]) <= 1e-8 * span ||
                          (std::isfinite(upper[i]) && std::abs(theta[i] - upper[i]) <= 1e-8 * span);
    if (!at_bound) free.push_back(i);
  }
  const int f = static_cast<int>(free.size());
  Eigen::MatrixXd bread = Eigen::MatrixXd::Zero(f, f), meat = Eigen::MatrixXd::Zero(f, f);
  double chi_square = 0.0;
  for (const MapToFit& m : maps) {
    Eigen::VectorXd r;
    Eigen::Matrix<double, Eigen::Dynamic, kParameters, Eigen::RowMajor> J;
    evaluate(m, form, theta, r, J);
    Eigen::MatrixXd Jf(J.rows(), f);
    for (int a = 0; a < f; ++a) Jf.col(a) = J.col(free[a]);
    bread += Jf.transpose() * Jf;
    const Eigen::VectorXd g = Jf.transpose() * r;
    meat += g * g.transpose();
    chi_square += r.squaredNorm();
    out.n_points += static_cast<long>(r.size());
    fit.scene_rms.push_back(std::sqrt(r.squaredNorm() / double(r.size())));
  }
  out.rms = std::sqrt(chi_square / double(out.n_points));
  const double S = double(maps.size());
  const Eigen::MatrixXd bread_inverse = bread.ldlt().solve(Eigen::MatrixXd::Identity(f, f));
  const Eigen::MatrixXd V = bread_inverse * meat * bread_inverse * (S / (S - 1.0));
  out.standard_error.fill(std::numeric_limits<double>::quiet_NaN());
  for (auto& row : out.covariance) row.fill(std::numeric_limits<double>::quiet_NaN());
  // The meat has rank ≤ S: with no more scenes than free parameters some combination would get a
  // zero variance, so there are no standard errors at all.
  for (int a = 0; a < f && maps.size() > free.size(); ++a) {
    out.standard_error[free[a]] = std::sqrt(V(a, a));
    for (int b = 0; b < f; ++b) out.covariance[free[a]][free[b]] = V(a, b);
  }
  for (const std::string& source : sources) out.scenes.push_back(std::filesystem::path(source).stem().string());
  return fit;
}

}  // namespace granflow::pipeline
