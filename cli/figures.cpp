#include "figures.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gnuplot_figure.hpp"
#include "granflow/continuum/validation.hpp"

namespace granflow::cli {
namespace {

std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// The columns of a map as [z][y] rows for GnuplotFigure::grid_data (x axis = z, y axis = y).
std::vector<std::vector<double>> by_column(const io::SectionMap& map) {
  std::vector<std::vector<double>> out(map.cols(), std::vector<double>(map.rows()));
  for (Eigen::Index k = 0; k < map.cols(); ++k)
    for (Eigen::Index i = 0; i < map.rows(); ++i) out[k][i] = map(i, k);
  return out;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out.push_back('\\');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

}  // namespace

std::string run_label(const io::Scene& scene) {
  std::ostringstream s;
  s << "{/Symbol m}_{pw} = " << scene.channel.wall_friction << ", N = " << scene.particles.count
    << ", {/Symbol b} = " << scene.channel.inclination_deg;
  return s.str();
}
std::string run_label(const io::Profiles& p) { return run_label(p.scene); }

HistoryRun history_run(const io::Profiles& p) {
  HistoryRun h;
  h.label = run_label(p);
  const double tilt = p.measured("tilt_time", NAN);
  if (!p.history.count("time") || !std::isfinite(tilt)) return h;
  h.time = to_vector(p.history.at("time"));
  h.kinetic_energy = to_vector(p.history.at("kinetic_energy"));
  h.flow_velocity = to_vector(p.history.at("flow_velocity"));
  for (double& t : h.time) t -= tilt;
  const double steady = p.measured("steady_state_time", NAN);  // after the tilt; −1: not reached
  h.steady_time = steady >= 0.0 ? steady : NAN;
  h.measured_from = p.measured("measurement_start", NAN) - tilt;
  h.measured_to = h.measured_from + double(p.scene.run.sets) * p.scene.run.set_time;
  return h;
}

std::string history_figure(const std::vector<HistoryRun>& runs, const std::string& folder) {
  GnuplotFigure fig(1300, 720);
  std::ostringstream plot[2];
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const HistoryRun& h = runs[r];
    const std::string id = "run" + std::to_string(r), colour = " lc " + std::to_string(r + 1);
    fig.data(id, {h.time, h.flow_velocity, h.kinetic_energy});
    std::vector<std::vector<double>> sets(3), steady(3);
    auto add_row = [&](std::vector<std::vector<double>>& block, std::size_t k) {
      block[0].push_back(h.time[k]);
      block[1].push_back(h.flow_velocity[k]);
      block[2].push_back(h.kinetic_energy[k]);
    };
    for (std::size_t k = 0; k < h.time.size(); ++k) {
      if (h.time[k] >= h.measured_from && h.time[k] <= h.measured_to) add_row(sets, k);
      if (steady[0].empty() && h.time[k] >= h.steady_time) add_row(steady, k);
    }
    for (int c = 0; c < 2; ++c) {
      plot[c] << (r ? ", " : "") << "$" << id << " using 1:" << c + 2 << " with lines lw 1" << colour << " title "
              << quoted(h.label);
      if (!sets[0].empty()) plot[c] << ", $" << id << "s using 1:" << c + 2 << " with lines lw 4" << colour << " notitle";
      if (!steady[0].empty()) plot[c] << ", $" << id << "t using 1:" << c + 2 << " with points pt 7 ps 1.5" << colour << " notitle";
    }
    if (!sets[0].empty()) fig.data(id + "s", sets);
    if (!steady[0].empty()) fig.data(id + "t", steady);
  }
  std::ostringstream s;
  s << "set multiplot layout 2,1 title 'flow history (thick: averaged sets, dot: steady-state test passed)'\n"
    << "set rmargin at screen 0.8\nset key at screen 0.99, screen 0.92 right top font ',9'\nset xlabel 'time since the tilt (d/g)^{1/2}'\n"
    << "set ylabel 'mass-averaged v_x / (g d)^{1/2}'\nplot " << plot[0].str() << "\n"
    << "unset key\nset ylabel 'kinetic energy per particle / m g d'\nplot " << plot[1].str() << "\n"
    << "unset multiplot\n";
  fig.script(s.str());
  return fig.render(folder, "flow_history");
}

// The paper's Fig. 3: the centre-line vx, φ, n, q6, τxy, γ̇, u and I of every run (points: DEM;
// lines: the continuum prediction of vx, φ and q6 where the run has one). A field no run has is
// left out, and the panels fill one row up to four, two rows beyond.
std::string centreline_profiles_figure(const std::vector<ProfileRun>& runs, const std::string& folder) {
  struct Panel {
    const char* field;  // nullptr: n from the fine bins
    const char* label;
  };
  const Panel all[] = {{"vx", "v_x"},
                       {"phi", "{/Symbol f}"},
                       {nullptr, "n"},
                       {"q6", "q_6"},
                       {"shear_stress", "{/Symbol t}_{xy}"},
                       {"shear_rate", "dv_x/dy"},
                       {"u_rms", "u"},
                       {"inertial_number", "I"}};
  std::vector<Panel> panels;
  for (const Panel& panel : all) {
    bool measured = !panel.field;
    for (const ProfileRun& run : runs) measured = measured || run.dem->mean.count(panel.field);
    if (measured) panels.push_back(panel);
  }
  const int rows = panels.size() > 4 ? 2 : 1, columns = (int(panels.size()) + rows - 1) / rows;
  GnuplotFigure fig(1400, rows == 2 ? 960 : 540);
  std::vector<std::ostringstream> plot(panels.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const io::Profiles& p = *runs[r].dem;
    std::string id = "run";
    id.append(std::to_string(r));
    auto centre = [&](const char* name) {
      return p.mean.count(name) ? to_vector(continuum::centre_line(p.z, p.mean.at(name)))
                                : std::vector<double>(p.y.size(), NAN);
    };
    std::vector<std::vector<double>> data = {to_vector(p.y)};
    for (const Panel& panel : panels)
      if (panel.field) data.push_back(centre(panel.field));
    fig.data(id, data);
    fig.data(id + "n", {to_vector(p.fine_y), to_vector(continuum::centre_line(p.z, p.fine_number_density))});
    const std::string colour = " lc " + std::to_string(r + 1), title = " title " + quoted(runs[r].label);
    int column = 2;
    for (std::size_t c = 0; c < panels.size(); ++c) {
      const std::string from = panels[c].field ? " using " + std::to_string(column++) + ":1 with points pt 7 ps 0.5"
                                               : "n using 2:1 with lines";
      plot[c] << (r ? ", " : "") << "$" << id << from << colour << title;
    }
    if (runs[r].prediction) {
      const io::Field& f = *runs[r].prediction;
      fig.data(id + "c", {to_vector(f.y), to_vector(continuum::centre_line(f.z, f.map("vx"))),
                          to_vector(continuum::centre_line(f.z, f.map("phi"))),
                          to_vector(continuum::centre_line(f.z, f.map("q6")))});
      const std::pair<const char*, int> predicted[] = {{"vx", 2}, {"phi", 3}, {"q6", 4}};
      for (std::size_t c = 0; c < panels.size(); ++c)
        for (const auto& [field, col] : predicted)
          if (panels[c].field && std::string(panels[c].field) == field)
            plot[c] << ", $" << id << "c using " << col << ":1 with lines" << colour << " notitle";
    }
  }
  std::ostringstream s;
  s << "set multiplot layout " << rows << "," << columns << " margins 0.05,0.98," << (rows == 2 ? "0.17" : "0.3")
    << ",0.92 spacing 0.05,0.1 title 'centre-line profiles (points: DEM, lines: continuum), the paper''s Fig. 3'\n"
    << "set ylabel 'y/d'\nunset key\n";
  s << "set format x '%.3g'\nset xtics font ',8'\n";
  for (std::size_t c = 0; c < panels.size(); ++c) {
    // One key for all panels, below them (the panels leave no room for seven runs), from the
    // v_x panel: DEM points.
    if (c == 0) s << "set key at screen 0.5, screen 0.01 center bottom font ',9' maxrows 3\n";
    if (c == 1) s << "unset key\n";
    s << "set xlabel '" << panels[c].label << "'\nplot " << plot[c].str() << "\n";
  }
  s << "unset multiplot\n";
  fig.script(s.str());
  return fig.render(folder, "centreline_profiles");
}

std::string cross_section_figure(const ProfileRun& run, const std::string& folder, const std::string& name) {
  const io::Profiles& p = *run.dem;
  GnuplotFigure fig(run.prediction ? 1000 : 520, 800);
  fig.grid_data("dq6", to_vector(p.z), to_vector(p.y), by_column(p.field("q6")));
  fig.grid_data("dvx", to_vector(p.z), to_vector(p.y), by_column(p.field("vx")));
  std::ostringstream s;
  s << "set multiplot layout 2," << (run.prediction ? 2 : 1) << " title " << quoted(run.label) << "\n"
    << "set view map\nset size ratio -1\nset xlabel 'z/d'\nset ylabel 'y/d'\nset palette rgb 33,13,10\n";
  auto panel = [&](const std::string& block, const std::string& title, const std::string& range) {
    s << "set title " << quoted(title) << "\nset cbrange " << range << "\nplot $" << block << " using 1:2:3 with image notitle\n";
  };
  double vmax = p.field("vx").maxCoeff();
  if (run.prediction) {
    const io::Field& f = *run.prediction;
    fig.grid_data("cq6", to_vector(f.z), to_vector(f.y), by_column(f.map("q6")));
    fig.grid_data("cvx", to_vector(f.z), to_vector(f.y), by_column(f.map("vx")));
    vmax = std::max(vmax, f.map("vx").maxCoeff());
  }
  std::ostringstream vrange;
  vrange << "[0:" << vmax << "]";
  panel("dq6", "q_6, DEM", "[0:1]");
  if (run.prediction) panel("cq6", "q_6, continuum input", "[0:1]");
  panel("dvx", "v_x, DEM", vrange.str());
  if (run.prediction) panel("cvx", "v_x, continuum", vrange.str());
  s << "unset multiplot\n";
  fig.script(s.str());
  return fig.render(folder, name);
}

namespace {

// Splits points into disordered / ordered / partially ordered columns of (I, mu, phi, q6).
void add_groups(GnuplotFigure& fig, const std::vector<RheologyPoint>& points, double below, double above) {
  std::vector<std::vector<double>> groups[3];
  for (auto& g : groups) g.assign(4, {});
  for (const RheologyPoint& p : points) {
    int g = p.q6 < below ? 0 : (p.q6 > above ? 1 : 2);
    groups[g][0].push_back(p.I);
    groups[g][1].push_back(p.mu);
    groups[g][2].push_back(p.phi);
    groups[g][3].push_back(p.q6);
  }
  fig.data("dis", groups[0]);
  fig.data("ord", groups[1]);
  fig.data("part", groups[2]);
}

// The μ axis label and the file-name suffix of a friction measure.
std::string mu_label(fitting::FrictionMeasure measure) {
  return measure == fitting::FrictionMeasure::invariant ? "{/Symbol m} = |{/Symbol t}|/P" : "{/Symbol m}_c = |({/Symbol s}_{xy}, {/Symbol s}_{xz})|/P_h";
}
std::string file_suffix(fitting::FrictionMeasure measure) {
  return measure == fitting::FrictionMeasure::invariant ? "" : "_continuum";
}

}  // namespace

std::string rheology_figure(const std::vector<RheologyPoint>& points, const fitting::Rheology& rheology,
                            fitting::FrictionMeasure measure, double disordered_below, double ordered_above,
                            const std::string& folder) {
  GnuplotFigure fig(1100, 450);
  add_groups(fig, points, disordered_below, ordered_above);
  double I_min = 1.0, I_max = 1e-3;
  for (const RheologyPoint& p : points) I_min = std::min(I_min, p.I), I_max = std::max(I_max, p.I);
  const auto& d = rheology.disordered;
  const auto& o = rheology.ordered;
  std::ostringstream s;
  s.precision(10);
  s << "mu(I, ms, mm, I0) = ms + (mm - ms) * I / (I + I0)\nphi(I, pm, a, b) = pm - a * I**b\n"
    << "set multiplot layout 1,2\nset logscale x\nset xlabel 'I'\nset key top left\nset samples 400\n"
    << "set xrange [" << 0.5 * I_min << ":" << 2.0 * I_max << "]\n"
    << "set ylabel '" << mu_label(measure) << "'\nplot $dis using 1:2 with points pt 7 ps 0.5 lc 1 title 'disordered (q_6 < "
    << disordered_below << ")', $ord using 1:2 with points pt 6 ps 0.6 lc 2 title 'ordered (q_6 > " << ordered_above
    << ")', mu(x," << d.mu_s << "," << d.mu_m << "," << d.I0 << ") lc 1 lw 2 title 'fit, disordered', mu(x," << o.mu_s
    << "," << o.mu_m << "," << o.I0 << ") lc 2 lw 2 dt 2 title 'fit, ordered'\n"
    << "set ylabel '{/Symbol f}'\nset key top right\nplot $dis using 1:3 with points pt 7 ps 0.5 lc 1 notitle, "
    << "$ord using 1:3 with points pt 6 ps 0.6 lc 2 notitle, phi(x," << d.phi_max << "," << d.a << "," << d.b
    << ") lc 1 lw 2 notitle, phi(x," << o.phi_max << "," << o.a << "," << o.b << ") lc 2 lw 2 dt 2 notitle\n"
    << "unset multiplot\n";
  fig.script(s.str());
  return fig.render(folder, "rheology_mu_phi_I" + file_suffix(measure));
}

std::string parity_figure(const std::vector<RheologyPoint>& points, const fitting::Rheology& rheology,
                          fitting::FrictionMeasure measure, double disordered_below, double ordered_above,
                          const std::string& folder) {
  // Columns per group: measured μ, predicted μ, measured φ, predicted φ.
  const char* names[3] = {"dis", "ord", "part"};
  std::vector<std::vector<double>> groups[3];
  for (auto& g : groups) g.assign(4, {});
  double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
  for (const RheologyPoint& p : points) {
    int g = p.q6 < disordered_below ? 0 : (p.q6 > ordered_above ? 1 : 2);
    double values[4] = {p.mu, rheology.mu(p.I, p.q6), p.phi, rheology.phi(p.I, p.q6)};
    for (int c = 0; c < 4; ++c) {
      groups[g][c].push_back(values[c]);
      lo[c / 2] = std::min(lo[c / 2], values[c]);
      hi[c / 2] = std::max(hi[c / 2], values[c]);
    }
  }
  GnuplotFigure fig(1000, 480);
  for (int g = 0; g < 3; ++g) fig.data(names[g], groups[g]);
  std::ostringstream s;
  auto range = [&](int c) {
    double pad = 0.05 * (hi[c] - lo[c]) + 1e-3;
    std::ostringstream text;
    text << "[" << lo[c] - pad << ":" << hi[c] + pad << "]";
    return text.str();
  };
  auto panel = [&](int c, const std::string& label) {
    s << "set xrange " << range(c / 2) << "\nset yrange " << range(c / 2) << "\n"
      << "set xlabel '" << label << " (DEM)'\nset ylabel '" << label << "_{th}'\n"
      << "plot $dis using " << c + 1 << ":" << c + 2 << " with points pt 7 ps 0.6 lc 1 title 'disordered', "
      << "$ord using " << c + 1 << ":" << c + 2 << " with points pt 6 ps 0.7 lc 2 title 'ordered', "
      << "$part using " << c + 1 << ":" << c + 2 << " with points pt 4 ps 0.7 lw 2 lc 3 title 'partially ordered', "
      << "x lc 0 notitle, 1.1*x lc 0 dt 2 title '±10 %', 0.9*x lc 0 dt 2 notitle\n";
  };
  s << "set multiplot layout 1,2\nset key top left font ',8'\nset size ratio 1\n";
  panel(0, measure == fitting::FrictionMeasure::invariant ? "{/Symbol m}" : "{/Symbol m}_c");
  panel(2, "{/Symbol f}");
  s << "unset multiplot\n";
  fig.script(s.str());
  return fig.render(folder, "rheology_parity" + file_suffix(measure));
}

}  // namespace granflow::cli
