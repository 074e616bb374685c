#include "granflow/pipeline/prediction_band.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "granflow/fitting/rheology_fit.hpp"
#include "granflow/io/error.hpp"

namespace granflow::pipeline {
namespace {

enum class Group { disordered, ordered, wall_ratio, lateral_stress, sliding_fraction, closure, nonlocal_amplitude };

// One parameter of θ: where it lives in the rheology file, and its standard error.
struct Slot {
  Group group;
  // kParameters index (states), closure parameter index, k index (lateral stress; with linear_I
  // 0 and 1 move both states' k0 or k1), 0 (wall ratio, sliding fraction, A)
  int index = 0;
  bool shared = false;     // a rheology parameter both states share
  double standard_error = 0.0;
};

double& rheology_slot(fitting::RheologyParameters& p, fitting::Parameter which) {
  switch (which) {
    case fitting::Parameter::mu_s: return p.mu_s;
    case fitting::Parameter::mu_m: return p.mu_m;
    case fitting::Parameter::I0: return p.I0;
    case fitting::Parameter::phi_max: return p.phi_max;
    case fitting::Parameter::a: return p.a;
    case fitting::Parameter::b: return p.b;
  }
  throw Error("prediction band: unknown rheology parameter");
}

const fitting::StateFitSummary& summary_of(const fitting::RheologyFile& f, Group g) {
  return g == Group::disordered ? f.disordered_fit : f.ordered_fit;
}

bool is_shared(const fitting::StateFitSummary& s, const char* name) {
  return std::find(s.shared.begin(), s.shared.end(), name) != s.shared.end();
}

// ρ between two parameters of one state's fit (0 where the file has none).
double correlation_in(const fitting::StateFitSummary& s, const char* a, const char* b) {
  if (std::string(a) == b) return 1.0;
  const auto& names = s.correlation_parameters;
  const auto ia = std::find(names.begin(), names.end(), a), ib = std::find(names.begin(), names.end(), b);
  if (ia == names.end() || ib == names.end()) return 0.0;
  const double rho = s.correlation[std::size_t(ia - names.begin())][std::size_t(ib - names.begin())];
  return std::isfinite(rho) ? rho : 0.0;
}

std::vector<Slot> slots_of(const BandInputs& in) {
  const fitting::RheologyFile& f = *in.rheology;
  std::vector<Slot> slots;
  for (Group g : {Group::disordered, Group::ordered}) {
    const fitting::StateFitSummary& s = summary_of(f, g);
    for (std::size_t i = 0; i < fitting::kParameters.size(); ++i) {
      const char* name = fitting::parameter_name(fitting::kParameters[i]);
      const bool shared = is_shared(s, name);
      if (shared && g == Group::ordered) continue;  // counted once, with the disordered state
      const auto se = s.standard_error.find(name);
      if (se == s.standard_error.end() || !(std::isfinite(se->second) && se->second > 0.0)) continue;
      slots.push_back({g, int(i), shared, se->second});
    }
  }
  const auto has_error = [](double se) { return std::isfinite(se) && se > 0.0; };
  if (in.scene.continuum.wall_law == io::WallLaw::lateral_stress && f.rheology.lateral_stress_ratio && f.wall_sliding_fraction) {
    const fitting::LateralStressRatio& law = *f.rheology.lateral_stress_ratio;
    const int n = law.form == fitting::LateralStressForm::linear_I ? 2 : 4;
    for (int i = 0; i < n; ++i)
      if (has_error(std::sqrt(law.covariance(i, i))))
        slots.push_back({Group::lateral_stress, i, false, std::sqrt(law.covariance(i, i))});
    if (has_error(f.wall_sliding_fraction->standard_error))
      slots.push_back({Group::sliding_fraction, 0, false, f.wall_sliding_fraction->standard_error});
  } else if (f.wall_friction_ratio && has_error(f.wall_friction_ratio->standard_error)) {
    slots.push_back({Group::wall_ratio, 0, false, f.wall_friction_ratio->standard_error});
  }
  if (in.from_closure && f.order_closure)
    for (int i = 0; i < int(f.order_closure->parameter_count()); ++i) {
      const double se = f.order_closure_fit.standard_error[std::size_t(i)];
      if (std::isfinite(se) && se > 0.0) slots.push_back({Group::closure, i, false, se});
    }
  // A (index 0; A_d with an A per state, and A_o index 1), where the prediction is nonlocal with the
  // file's fitted A (a scene's own A has no error)
  const io::ContinuumSpec& cs = in.scene.continuum;
  if (cs.rheology == io::RheologyModel::nonlocal && !cs.nonlocal_amplitude && !cs.nonlocal_amplitude_ordered &&
      f.nonlocal_amplitude) {
    const fitting::NonlocalAmplitude& a = *f.nonlocal_amplitude;
    if (has_error(a.standard_error)) slots.push_back({Group::nonlocal_amplitude, 0, false, a.standard_error});
    if (a.ordered && has_error(a.ordered_standard_error))
      slots.push_back({Group::nonlocal_amplitude, 1, false, a.ordered_standard_error});
  }
  return slots;
}

bool is_state(Group g) { return g == Group::disordered || g == Group::ordered; }

// V_ab (see the header for the blocks).
double covariance(const fitting::RheologyFile& f, const Slot& a, const Slot& b) {
  const double ss = a.standard_error * b.standard_error;
  if (is_state(a.group) && is_state(b.group)) {
    const char* na = fitting::parameter_name(fitting::kParameters[std::size_t(a.index)]);
    const char* nb = fitting::parameter_name(fitting::kParameters[std::size_t(b.index)]);
    if (a.group == b.group) return ss * correlation_in(summary_of(f, a.group), na, nb);
    if (a.shared || b.shared) return ss * correlation_in(f.ordered_fit, na, nb);  // a shared one meets the other state
    return 0.0;  // the two states' own parameters: filled in by cross_state_covariance
  }
  if (a.group == Group::closure && b.group == Group::closure) {
    if (a.index == b.index) return a.standard_error * a.standard_error;
    const double c = f.order_closure_fit.covariance[std::size_t(a.index)][std::size_t(b.index)];
    return std::isfinite(c) ? c : 0.0;
  }
  if (a.group == Group::lateral_stress && b.group == Group::lateral_stress)
    return f.rheology.lateral_stress_ratio->covariance(a.index, b.index);
  if (a.group == Group::nonlocal_amplitude && b.group == Group::nonlocal_amplitude && a.index != b.index) {
    const double c = f.nonlocal_amplitude->correlation;  // of ln A_d and ln A_o: of A_d and A_o to first order
    return std::isfinite(c) ? ss * c : 0.0;
  }
  return a.group == b.group ? ss : 0.0;  // the wall ratio, f, A, with themselves; groups are uncorrelated
}

// The rheology file with θ moved by `step` (one entry per slot).
fitting::RheologyFile moved(const fitting::RheologyFile& f, const std::vector<Slot>& slots, const Eigen::VectorXd& step) {
  fitting::RheologyFile m = f;
  for (std::size_t s = 0; s < slots.size(); ++s) {
    const Slot& slot = slots[s];
    const double d = step[Eigen::Index(s)];
    if (is_state(slot.group)) {
      const fitting::Parameter p = fitting::kParameters[std::size_t(slot.index)];
      if (slot.group == Group::disordered || slot.shared) rheology_slot(m.rheology.disordered, p) += d;
      if (slot.group == Group::ordered || slot.shared) rheology_slot(m.rheology.ordered, p) += d;
    } else if (slot.group == Group::wall_ratio) {
      m.wall_friction_ratio->value += d;
    } else if (slot.group == Group::sliding_fraction) {
      m.wall_sliding_fraction->value += d;
    } else if (slot.group == Group::lateral_stress) {
      fitting::LateralStressRatio& law = *m.rheology.lateral_stress_ratio;
      law.k[std::size_t(slot.index)] += d;
      if (law.form == fitting::LateralStressForm::linear_I) law.k[std::size_t(slot.index) + 2] += d;
    } else if (slot.group == Group::nonlocal_amplitude) {
      (slot.index == 0 ? m.nonlocal_amplitude->value : *m.nonlocal_amplitude->ordered) += d;
    } else {
      (*m.order_closure).*fitting::kOrderClosureMembers[std::size_t(slot.index)] += d;
    }
  }
  return m;
}

// The joint fit couples the states only through their shared parameters s: no residual involves
// both states' own parameters, so the information matrix has no d–o block, the states' own
// parameters are independent given s, and
//   V_do = V_ds V_ss⁻¹ V_so.
void cross_state_covariance(const std::vector<Slot>& slots, Eigen::MatrixXd& V) {
  std::vector<int> own_d, own_o, shared;
  for (int i = 0; i < int(slots.size()); ++i) {
    const Slot& s = slots[std::size_t(i)];
    if (s.shared) shared.push_back(i);
    else if (s.group == Group::disordered) own_d.push_back(i);
    else if (s.group == Group::ordered) own_o.push_back(i);
  }
  if (shared.empty() || own_d.empty() || own_o.empty()) return;
  auto block = [&](const std::vector<int>& rows, const std::vector<int>& cols) {
    Eigen::MatrixXd m(rows.size(), cols.size());
    for (std::size_t r = 0; r < rows.size(); ++r)
      for (std::size_t c = 0; c < cols.size(); ++c) m(Eigen::Index(r), Eigen::Index(c)) = V(rows[r], cols[c]);
    return m;
  };
  const Eigen::MatrixXd V_do = block(own_d, shared) * block(shared, shared).ldlt().solve(block(shared, own_o));
  for (std::size_t r = 0; r < own_d.size(); ++r)
    for (std::size_t c = 0; c < own_o.size(); ++c)
      V(own_d[r], own_o[c]) = V(own_o[c], own_d[r]) = V_do(Eigen::Index(r), Eigen::Index(c));
}

// The q6 source of one solve: the closure of the moved file at the scene's μpw, or the fixed map.
continuum::Q6Source band_q6(const BandInputs& inputs, const fitting::RheologyFile& rheology) {
  if (!inputs.from_closure) return inputs.fixed_q6;
  if (!rheology.order_closure) throw Error(rheology.source + ": no order_closure section", ErrorKind::bad_input);
  return continuum::q6_from_closure(*rheology.order_closure, inputs.scene.channel.wall_friction, rheology.source);
}

}  // namespace

PredictionBand prediction_band(const BandInputs& inputs, const continuum::Prediction& central,
                               const std::function<void(int done, int axes)>& progress) {
  const fitting::RheologyFile& f = *inputs.rheology;
  const std::vector<Slot> slots = slots_of(inputs);
  const int k = static_cast<int>(slots.size());
  PredictionBand band;
  band.parameters = k;
  const io::SectionMap& vx = central.field.map("vx");
  band.vx_std = io::SectionMap::Zero(vx.rows(), vx.cols());
  if (k == 0) return band;

  Eigen::MatrixXd V(k, k);
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) V(a, b) = covariance(f, slots[std::size_t(a)], slots[std::size_t(b)]);
  cross_state_covariance(slots, V);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> axes(V);
  if (axes.info() != Eigen::Success) throw Error("prediction band: the parameter covariance has no eigen-decomposition");

  // F at θ + step: the flow rate and the vx map, or nothing where no steady state is found.
  struct Outputs {
    bool found = false;
    double flow_rate = 0.0;
    io::SectionMap vx;
  };
  // A moved closure's coupled solve starts from the central prediction's stress ratio: on its
  // steady state (the branch the central one is on, where there are two), a few passes away.
  continuum::PredictionOptions options;
  if (inputs.from_closure && central.order_passes > 0)
    options.initial_stress_ratio =
        continuum::stress_ratio_of(central.field, std::tan(io::inclination_rad(inputs.scene.channel)));
  auto solve = [&](const Eigen::VectorXd& step) {
    const fitting::RheologyFile m = moved(f, slots, step);
    const io::Scene scene = fitting::continuum_scene(m, inputs.scene);
    ++band.solves;
    Outputs out;
    try {
      const continuum::Prediction p = continuum::predict(scene, m.rheology, band_q6(inputs, m), options);
      out = {true, p.flow_rate, p.field.map("vx")};
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::no_solution && e.kind() != ErrorKind::bad_input) throw;
    }
    return out;
  };

  const double largest = std::max(axes.eigenvalues().maxCoeff(), 0.0);
  // the axes the fit leaves a spread in
  std::vector<int> spread_axes;
  for (int i = 0; i < k; ++i)
    if (axes.eigenvalues()[i] > 1e-14 * largest) spread_axes.push_back(i);
  double variance_Q = 0.0;
  io::SectionMap variance_vx = io::SectionMap::Zero(vx.rows(), vx.cols());
  int one_sided = 0, unbounded = 0;
  for (std::size_t a = 0; a < spread_axes.size(); ++a) {
    const int i = spread_axes[a];
    const Eigen::VectorXd step = std::sqrt(axes.eigenvalues()[i]) * axes.eigenvectors().col(i);
    if (progress) progress(int(a), int(spread_axes.size()));
    const Outputs plus = solve(step), minus = solve(-step);
    if (!plus.found && !minus.found) {
      ++unbounded;
      continue;
    }
    // ½ (F₊ − F₋), or the one side's F± − F₀
    double dQ;
    io::SectionMap dvx;
    if (plus.found && minus.found) {
      dQ = 0.5 * (plus.flow_rate - minus.flow_rate);
      dvx = 0.5 * (plus.vx - minus.vx);
    } else {
      ++one_sided;
      const Outputs& side = plus.found ? plus : minus;
      dQ = side.flow_rate - central.flow_rate;
      dvx = side.vx - vx;
    }
    variance_Q += dQ * dQ;
    variance_vx += dvx.cwiseProduct(dvx);
  }
  if (progress) progress(int(spread_axes.size()), int(spread_axes.size()));
  band.flow_rate_std = unbounded ? std::numeric_limits<double>::infinity() : std::sqrt(variance_Q);
  band.vx_std = variance_vx.cwiseSqrt();
  if (unbounded) band.vx_std.setConstant(std::numeric_limits<double>::infinity());
  if (unbounded)
    band.note = std::to_string(unbounded) + " axes without a steady state one standard deviation away on either side: unbounded";
  else if (one_sided)
    band.note = std::to_string(one_sided) + " axes one-sided (no steady state on the other side)";
  return band;
}

}  // namespace granflow::pipeline
