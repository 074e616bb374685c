#include "granflow/dem/lammps_deck.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A number with every digit a double holds, so LAMMPS reads back the same value.
std::string num(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// "kn kt γn γt μ 1" (dampflag 1: tangential dashpot on).
std::string law_arguments(const LammpsGranularLaw& law) {
  return num(law.kn) + " " + num(law.kt) + " " + num(law.gamma_n) + " " + num(law.gamma_t) + " " + num(law.mu) + " 1";
}

// The nominal masses the LAMMPS rates are matched at (lammps_deck.hpp).
double nominal_mass(const io::Scene& scene) {
  const double d = scene.particles.diameter;
  return io::kParticleDensity * kPi * d * d * d / 6.0;
}

ContactLaw softened(ContactLaw law, const SettleOptions& settle) {
  law.kn /= settle.softening;
  law.kt /= settle.softening;
  return law;
}

// pair_style and the sidewall fix of a contact law (production or softened).
std::string contact_commands(const Model& model, double m, double half_width) {
  return "pair_style      gran/hooke/history " + law_arguments(lammps_granular_law(model.particle_law, 0.5 * m)) +
         "\npair_coeff      * *\n"
         "fix             walls flow wall/gran hooke/history " +
         law_arguments(lammps_granular_law(model.wall_law, m)) + " zplane " + num(-half_width) + " " + num(half_width) +
         " contacts\n";
}

}  // namespace

LammpsGranularLaw lammps_granular_law(const ContactLaw& law, double m_eff) {
  // granflow: dashpot coefficient γn m_eff = a_n √(kn m_eff)  ⇒  the rate γn = a_n √(kn/m_eff).
  const double gamma_n = law.damping_factor * std::sqrt(law.kn / m_eff);
  return {law.kn, law.kt, gamma_n, law.gamma_t_over_gamma_n * gamma_n, law.mu};
}

double lammps_base_mass_ratio() {
  // γn(m/2) · m m_b/(m + m_b) = a_n √(kn m)  ⇔  m_b/(m + m_b) = 1/√2  ⇔  m_b = m/(√2 − 1) = (1 + √2) m.
  return 1.0 + std::sqrt(2.0);
}

std::int64_t lammps_steps(double duration, double dt) { return static_cast<std::int64_t>(std::llround(duration / dt)); }

void write_lammps_data(const std::string& path, const Simulation& sim) {
  const ParticleState& s = sim.particles();
  const BumpyBase& b = sim.base();
  const double Lx = sim.model().length, half_width = 0.5 * sim.model().width;
  double y_low = 0.0, y_high = 0.0;
  for (double y : b.y) y_low = std::min(y_low, y);
  for (std::size_t i = 0; i < s.size(); ++i) y_high = std::max(y_high, s.y[i] + s.radius[i]);
  // boundary p f f: the y range must hold every particle for the whole run (a lost atom is an
  // error); the flow only falls from its inserted height, 20 d above it leave room for saltation.
  y_low -= 2.0 * b.radius;
  y_high += 20.0;
  const std::size_t n = s.size();
  std::vector<std::size_t> by_id(n);
  for (std::size_t i = 0; i < n; ++i) by_id[static_cast<std::size_t>(s.id[i])] = i;

  std::ostringstream out;
  out << "granflow channel: " << n << " flowing particles (type 1), " << b.size() << " base spheres (type 2)\n\n"
      << n + b.size() << " atoms\n2 atom types\n\n"
      << "0 " << num(Lx) << " xlo xhi\n"
      << num(y_low) << " " << num(y_high) << " ylo yhi\n"
      << num(-half_width) << " " << num(half_width) << " zlo zhi\n\n";
  // atom_style sphere: id type diameter density x y z. m = ρ π d³/6 with ρ = ρp (flowing) and
  // (1 + √2) ρp (base: lammps_deck.hpp).
  out << "Atoms # sphere\n\n";
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = by_id[k];
    const double x = s.x[i] - Lx * std::floor(s.x[i] / Lx);
    out << k + 1 << " 1 " << num(2.0 * s.radius[i]) << " " << num(sim.model().density) << " " << num(x) << " "
        << num(s.y[i]) << " " << num(s.z[i]) << "\n";
  }
  const double base_density = sim.model().density * lammps_base_mass_ratio();
  for (std::size_t k = 0; k < b.size(); ++k)
    out << n + k + 1 << " 2 " << num(2.0 * b.radius) << " " << num(base_density) << " " << num(b.x[k]) << " "
        << num(b.y[k]) << " " << num(b.z[k]) << "\n";
  out << "\nVelocities\n\n";
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = by_id[k];
    out << k + 1 << " " << num(s.vx[i]) << " " << num(s.vy[i]) << " " << num(s.vz[i]) << " " << num(s.wx[i]) << " "
        << num(s.wy[i]) << " " << num(s.wz[i]) << "\n";
  }
  for (std::size_t k = 0; k < b.size(); ++k) out << n + k + 1 << " 0 0 0 0 0 0\n";
  std::ofstream file(path);
  file << out.str();
  if (!file.flush()) throw Error(path + ": cannot write the LAMMPS data file");
}

std::string lammps_deck(const io::Scene& scene, const LammpsSchedule& schedule) {
  const Model model = model_from_scene(scene);
  const SettleOptions& settle = schedule.settle;
  const double m = nominal_mass(scene), half_width = 0.5 * scene.channel.width, dt = scene.run.dt;
  Model soft = model;
  soft.particle_law = softened(model.particle_law, settle);
  soft.wall_law = softened(model.wall_law, settle);
  const double soft_dt = dt * settle.dt_factor;
  // settle_untilted: checks after every check_interval while less than max_time has passed; it
  // may stop once min_time has passed and KE/N < threshold.
  const std::int64_t check_steps = lammps_steps(settle.check_interval, soft_dt);
  const double check_time = static_cast<double>(check_steps) * soft_dt;
  const auto checks_to = [&](double t) { return std::max<std::int64_t>(1, std::llround(std::ceil(t / check_time - 1e-9))); };
  const std::int64_t max_checks = checks_to(settle.max_time), min_checks = checks_to(settle.min_time);
  const double beta = io::inclination_rad(scene.channel);
  const auto g = gravity_at_inclination(beta);

  std::ostringstream d;
  d << "# granflow channel scene " << scene.source << " as a LAMMPS deck (written by granflow; see\n"
    << "# dem/include/granflow/dem/lammps_deck.hpp for the stages and the contact-law mapping).\n"
    << "# usage: [mpirun -np P] lmp -in in.granflow -var stage settle|flow|measure -var state FILE\n"
    << "#        -var out RESTART [-var steps N] [-var reset_clock 1] [-var observations FILE] [-var dumps DIR]\n"
    << "#        [-var read_data 1] (the state is a data file, not a restart)\n"
    << "variable        stage index settle\n"
    << "variable        state index " << kLammpsDataFile << "\n"
    << "variable        out index settled.restart\n"
    << "variable        steps index " << lammps_steps(schedule.transient_time, dt) << "\n"
    << "variable        reset_clock index 0\n"
    << "variable        read_data index 0\n"
    << "variable        observations index observations.txt\n"
    << "variable        dumps index " << kLammpsDumpFolder << "\n"
    << "variable        N equal " << scene.particles.count << "\n"
    << "units           lj\natom_style      sphere\ndimension       3\nboundary        p f f\nnewton          off\n"
    << "comm_modify     vel yes\n"
    << "# the flow is thin in y: split the box along x only\nprocessors      * 1 1\n"
    << "if \"${stage} == settle || ${read_data} == 1\" then \"read_data ${state}\" else \"read_restart ${state}\"\n"
    << "group           flow type 1\ngroup           base type 2\n"
    << "neighbor        0.1 bin\nneigh_modify    delay 0 every 1 check yes exclude group base base\n"
    << "# the base spheres are in no integrator: they never move\n"
    << "fix             nve flow nve/sphere\n"
    << "compute         ke_flow flow ke\ncompute         erot_flow flow erotate/sphere\n"
    << "# kinetic energy per particle (translational + rotational) and mass-averaged vx\n"
    << "variable        keper equal (c_ke_flow+c_erot_flow)/${N}\n"
    << "variable        vx equal vcm(flow,x)\n"
    << "thermo_style    custom step v_keper v_vx cpu\nthermo_modify   norm no flush yes\n"
    << "if \"${reset_clock} == 1\" then \"reset_timestep 0\"\n"
    << "if \"${stage} == settle\" then \"jump SELF settle\"\n"
    << "if \"${stage} == flow\" then \"jump SELF flow\"\n"
    << "if \"${stage} == measure\" then \"jump SELF measure\"\n"
    << "print           \"granflow deck: unknown stage ${stage} (settle, flow or measure)\"\nquit            1\n\n";

  d << "# ---- untilted settling with the softened law (kn/" << num(settle.softening) << ", dt*" << num(settle.dt_factor)
    << "), then the production law\nlabel           settle\n"
    << contact_commands(soft, m, half_width) << "fix             grav flow gravity 1.0 vector 0 -1 0\n"
    << "timestep        " << num(soft_dt) << "\nthermo          " << check_steps << "\n"
    << "variable        check loop " << max_checks << "\nlabel           settle_check\nrun             " << check_steps
    << "\nif \"(${check} >= " << min_checks << ") && (${keper} < " << num(settle.kinetic_energy_per_particle)
    << ")\" then \"jump SELF settle_relax\"\nnext            check\njump            SELF settle_check\n"
    << "label           settle_relax\nunfix           walls\n"
    << contact_commands(model, m, half_width) << "timestep        " << num(dt) << "\nrun             "
    << lammps_steps(settle.relax_time, dt) << "\n# the tilt is time 0\nreset_timestep  0\nwrite_restart   ${out}\n"
    << "jump            SELF end\n\n";

  const std::string tilted = "fix             grav flow gravity 1.0 vector " + num(g[0]) + " " + num(g[1]) + " 0\n";
  d << "# ---- tilted flow: KE/N and vx every observation interval (steady-state test)\nlabel           flow\n"
    << contact_commands(model, m, half_width) << tilted << "timestep        " << num(dt) << "\n"
    << "fix             observe flow print " << lammps_steps(schedule.observation_interval, dt)
    << " \"$(step) ${keper} ${vx}\" file ${observations} screen no\n"
    << "thermo          " << lammps_steps(schedule.observation_interval, dt) << "\nrun             ${steps}\n"
    << "write_restart   ${out}\njump            SELF end\n\n";

  const std::int64_t sample_steps = lammps_steps(scene.run.sample_interval, dt);
  d << "# ---- measurement: particles (with their sidewall contact: flag, force, contact point, radius)\n"
    << "# and contacts (ids, normal force fx fy fz on the first, tangential force p1 p2 p3) every sample\n"
    << "label           measure\n"
    << contact_commands(model, m, half_width) << tilted << "timestep        " << num(dt) << "\n"
    << "compute         contact_ids all property/local patom1 patom2 cutoff radius\n"
    << "compute         contact_force all pair/local fx fy fz p1 p2 p3 cutoff radius\n"
    << "dump            particles all custom " << sample_steps
    << " ${dumps}/particles.*.dump id type x y z vx vy vz omegax omegay omegaz diameter mass"
    << " f_walls[1] f_walls[2] f_walls[3] f_walls[4] f_walls[5] f_walls[6] f_walls[7] f_walls[8]\n"
    << "dump_modify     particles sort id pad 12 format float %.17g\n"
    << "dump            contacts all local " << sample_steps << " ${dumps}/contacts.*.dump"
    << " c_contact_ids[1] c_contact_ids[2] c_contact_force[1] c_contact_force[2] c_contact_force[3]"
    << " c_contact_force[4] c_contact_force[5] c_contact_force[6]\n"
    << "dump_modify     contacts pad 12 format float %.17g\n"
    << "thermo          " << sample_steps << "\nrun             ${steps}\nwrite_restart   ${out}\n\nlabel           end\n";
  return d.str();
}

std::string lammps_run_script(const io::Scene& scene, const LammpsSchedule& schedule, int ranks) {
  const double dt = scene.run.dt;
  const std::int64_t transient = lammps_steps(schedule.transient_time, dt);
  const std::int64_t measure = lammps_steps(double(scene.run.sets) * scene.run.set_time, dt);
  std::ostringstream s;
  s << "#!/bin/sh\n"
    << "# The granflow scene " << scene.source << " through LAMMPS on a fixed schedule (written by granflow):\n"
    << "# settle untilted, tilt, flow " << num(schedule.transient_time) << " time units (" << transient
    << " steps; no steady-state test),\n"
    << "# then measure " << scene.run.sets << " sets of " << num(scene.run.set_time) << " (" << measure
    << " steps) with particle and contact dumps every " << num(scene.run.sample_interval) << " in "
    << kLammpsDumpFolder << "/.\n"
    << "# RANKS, MPIRUN and LMP can be set in the environment (e.g. RANKS=64 MPIRUN=srun sh run.sh).\n"
    << "set -e\ncd \"$(dirname \"$0\")\"\n"
    << "RANKS=${RANKS:-" << ranks << "}\nMPIRUN=${MPIRUN:-mpirun}\nLMP=${LMP:-lmp}\nmkdir -p " << kLammpsDumpFolder
    << "\n"
    << "lammps() { $MPIRUN -np \"$RANKS\" $LMP -in " << kLammpsDeckFile << " \"$@\"; }\n"
    << "lammps -var stage settle -var state " << kLammpsDataFile << " -var out settled.restart -log settle.log\n"
    << "lammps -var stage flow -var state settled.restart -var reset_clock 1 -var steps " << transient
    << " -var out flowing.restart -var observations observations.txt -log flow.log\n"
    << "lammps -var stage measure -var state flowing.restart -var reset_clock 1 -var steps " << measure
    << " -var out measured.restart -log measure.log\n"
    << "echo \"coarse-grain with: granflow profiles " << kLammpsDumpFolder << "/*.dump --scene " << kLammpsSceneFile
    << " -o PROFILES.h5\"\n";
  return s.str();
}

}  // namespace granflow::dem
