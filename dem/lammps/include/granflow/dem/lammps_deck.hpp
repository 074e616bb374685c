#pragma once
// A LAMMPS input deck and data file that reproduce a granflow channel scene: the same base spheres,
// the same inserted particles (diameters, masses, velocities), the scene's L3 law, sidewalls,
// gravity, dt and periodic x. One deck (`in.granflow`) holds every stage of a profile run; the
// stage and its files are chosen with -var on the lmp command line:
//
//   stage settle   read the data file; untilted settling with the softened law (settling.hpp:
//                  kn/softening, dt·dt_factor) checked every check_interval until KE/N falls below
//                  the threshold after min_time (at most max_time), then relax_time with the
//                  production law; writes a restart (timestep reset to 0 at the tilt).
//   stage flow     read a restart; tilted gravity; run `steps`, printing "step KE/N vx" every
//                  observation interval to `observations` (the steady-state test's signals).
//   stage measure  read a restart; run `steps`, dumping particles and contacts every sample
//                  interval to `dumps`/particles.STEP.dump and contacts.STEP.dump.
//   reset_clock 1  resets the timestep to 0 before the run (the tilt, the measurement start).
//   read_data 1    reads the state as a data file in any stage (e.g. to dump a given state).
//
// Atoms: flowing particle with granflow id k is LAMMPS id k+1, type 1; base sphere b is id N+1+b,
// type 2. atom_style sphere, density ρp = 6/π (m = 1 for d = 1), so LAMMPS's m = ρ π d³/6 is
// granflow's mass to round-off. The base spheres are in no integrator (they never move).
//
// Contact law. LAMMPS's gran/hooke/history and fix wall/gran take each dashpot as a rate γ times
// the pair's effective mass: F_n = kn δ n − γn m_eff v_n, F_t = −kt Δs − γt m_eff v_t. granflow's
// law (contact_law.hpp) sets the dashpot coefficient γn m_eff = a_n √(kn m_eff) so that every
// contact has the scene's restitution e, i.e. γn = a_n √(kn/m_eff) depends on m_eff. One LAMMPS
// rate reproduces that exactly for one m_eff; the deck uses the nominal ones (d = scene diameter,
// m its mass):
//   particle pairs  γn = a_n √(kn/(m/2))       (m_eff = m/2)
//   sidewalls       γn = a_n √(kn/m)           (fix wall/gran, m_eff = m_i)
//   base spheres    pairs with the particle rate, but LAMMPS's m_eff = m_i m_b/(m_i + m_b) with
//                   the base mass m_b = (1 + √2) m: then γn m_eff = a_n √(kn m) at m_i = m, the
//                   native infinite-mass partner (a frozen base, LAMMPS's m_eff = m_i, would damp
//                   √2 times more: e = 0.84 instead of 0.88; docs/lammps.md "Mapping the contact law").
//   γt = gamma_t_over_gamma_n · γn in each case.
// What stays different: with polydispersity p, m_eff spans m_eff(1 ± 3p), so LAMMPS's damping of
// other pairs is off by a factor up to (1 ± 3p)^(1/2) (e within ±1 % for p = 0.05); LAMMPS's
// dashpot uses the mid-step velocity (dem/README.md "Dashpot time level": e = 0.491 against
// granflow's 0.4975 for e = 0.5); and the sidewall fix is redefined when settling ends (its
// tangential histories restart from zero; granflow keeps them); and at the setup of each LAMMPS
// run (step 0) gran/hooke/history gives a contact that slides with no stored shear (|Δs| = 0, e.g.
// any contact after read_data) no tangential force at all, for that one force evaluation.
// Measured from one settled state, all histories zero (tests/dem/lammps_engine_test.cpp): step-0
// forces equal to 1e-10 except at such contacts; after 1000 steps positions within 7e-7 and
// velocities within 1.4e-4 (monodisperse). Beyond that the runs part by chaos alone.
#include <string>

#include "granflow/dem/contact_law.hpp"
#include "granflow/dem/settling.hpp"
#include "granflow/dem/simulation.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {

// The five numbers of gran/hooke/history or fix wall/gran hooke/history (dampflag 1).
struct LammpsGranularLaw {
  double kn = 0.0, kt = 0.0, gamma_n = 0.0, gamma_t = 0.0, mu = 0.0;
};
// The LAMMPS rates that give granflow's dashpot at effective mass m_eff.
LammpsGranularLaw lammps_granular_law(const ContactLaw& law, double m_eff);
// m_b / m of the base spheres in the data file: 1 + √2 (see above).
double lammps_base_mass_ratio();

// The time steps of every stage, from the scene (durations rounded to whole steps as
// Simulation::advance does).
struct LammpsSchedule {
  SettleOptions settle;
  double observation_interval = 0.5;  // between steady-state observations (flow stage)
  double transient_time = 0.0;        // flow steps of the fixed-schedule run script
};

// The data file of a simulation's current state (x wrapped into [0, Lx)), with velocities.
void write_lammps_data(const std::string& path, const Simulation& sim);

// The deck (see above) for the scene's model; the data file, restarts and dumps are named by the
// -var settings, with the defaults of the fixed schedule in the same folder.
std::string lammps_deck(const io::Scene& scene, const LammpsSchedule& schedule);

// A shell script that runs the fixed schedule in its folder: settle, flow for transient_time,
// measure sets · set_time, with RANKS (default `ranks`), MPIRUN and LMP overridable from the
// environment; ends by printing the `granflow profiles` command that coarse-grains the dumps.
std::string lammps_run_script(const io::Scene& scene, const LammpsSchedule& schedule, int ranks);

// Steps of a duration at time step dt (llround, as Simulation::advance).
std::int64_t lammps_steps(double duration, double dt);

// File names inside a LAMMPS work folder.
inline constexpr const char* kLammpsDataFile = "scene.data";
inline constexpr const char* kLammpsDeckFile = "in.granflow";
inline constexpr const char* kLammpsRunScript = "run.sh";
inline constexpr const char* kLammpsSceneFile = "scene.toml";
inline constexpr const char* kLammpsDumpFolder = "dumps";

}  // namespace granflow::dem
