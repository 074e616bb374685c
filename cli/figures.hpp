#pragma once
// The figures of the reference paper, drawn from granflow's files (PNG through gnuplot):
//   Fig. 3  centre-line profiles of vx, φ, q6 and n for a series of runs, DEM points with the
//           continuum prediction as lines;
//   Fig. 4  cross-section maps of q6 and vx, DEM beside continuum;
//   Fig. 5  μ–I and φ–I of the ordered and disordered bins with both fits;
//   Fig. 6  predicted against measured μ and φ with the ±10 % band;
// and the DEM runs' flow histories (is the flow steady, and over what were the sets averaged).
#include <cmath>
#include <string>
#include <vector>

#include "granflow/fitting/friction_measure.hpp"
#include "granflow/fitting/rheology.hpp"
#include "granflow/io/field_file.hpp"
#include "granflow/io/profiles_file.hpp"

namespace granflow::cli {

struct ProfileRun {
  std::string label;
  const io::Profiles* dem = nullptr;
  const io::Field* prediction = nullptr;  // may be null
};

// One coarse-grained bin as the rheology figures see it.
struct RheologyPoint {
  double I, mu, phi, q6;
};

// A DEM run's flow history (dem/flow_history.hpp), times counted from the tilt.
struct HistoryRun {
  std::string label;
  std::vector<double> time, kinetic_energy, flow_velocity;
  double steady_time = NAN;                        // NaN: the steady-state test has not passed
  double measured_from = NAN, measured_to = NAN;   // the averaging sets; NaN: none yet
};

// A profiles file's flow history (/history; time empty when the file has none).
HistoryRun history_run(const io::Profiles& profiles);

// "μpw = 0.1, N = 4500, β = 28" in gnuplot's enhanced text, for keys and titles.
std::string run_label(const io::Scene& scene);
std::string run_label(const io::Profiles& profiles);

std::string centreline_profiles_figure(const std::vector<ProfileRun>& runs, const std::string& folder);
std::string cross_section_figure(const ProfileRun& run, const std::string& folder, const std::string& name);
// The points and the rheology are in one friction measure (fitting/friction_measure.hpp): it names
// the axis (μ = |τ|/P or μ_c = |(σxy, σxz)|/P_h) and the file (rheology_mu_phi_I[_continuum],
// rheology_parity[_continuum]).
std::string rheology_figure(const std::vector<RheologyPoint>& points, const fitting::Rheology& rheology,
                            fitting::FrictionMeasure measure, double disordered_below, double ordered_above,
                            const std::string& folder);
// Mass-averaged vx and kinetic energy per particle against the time since the tilt, a line per
// run, drawn thick over its sets, with a mark where it passed the steady-state test (flow_history).
std::string history_figure(const std::vector<HistoryRun>& runs, const std::string& folder);
std::string parity_figure(const std::vector<RheologyPoint>& points, const fitting::Rheology& rheology,
                          fitting::FrictionMeasure measure, double disordered_below, double ordered_above,
                          const std::string& folder);

}  // namespace granflow::cli
