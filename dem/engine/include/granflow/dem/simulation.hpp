#pragma once
// The DEM channel: flowing spheres (L3 contacts, velocity Verlet for translation and rotation)
// in a box periodic in x (length Lx), between sidewalls z = ±Lz/2 (friction μpw), on a fixed
// bumpy base (centres −thickness ≤ y ≤ 0), under gravity g.
//
// One step (LAMMPS fix nve/sphere order):
//   v += ½dt F/m,  ω += ½dt τ/I,  x += dt v           (first half kick, drift)
//   rebuild the neighbour list if some particle moved more than skin/2 since the last rebuild
//   F, τ ← gravity + contacts(x, v, ω)                 (contact law at the half-step velocities)
//   v += ½dt F/m,  ω += ½dt τ/I                        (second half kick)
// Threads: one OpenMP team per batch of steps. Each thread sums the contact forces of a run of
// the neighbour list's layers of cells straight into the force arrays (neighbour_list.hpp; the
// one layer two threads share is summed in a fixed order), so the result for a given thread
// count is deterministic; each thread integrates a static range of particles. Nothing is printed: progress goes through a callback.
#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "granflow/dem/bumpy_base.hpp"
#include "granflow/dem/contact_law.hpp"
#include "granflow/dem/neighbour_list.hpp"
#include "granflow/dem/particle_state.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::dem {

// Everything physical that is not particle state.
struct Model {
  double length = 20.0;                    // Lx, periodic
  double width = 10.0;                     // Lz, sidewalls at ±Lz/2
  std::array<double, 3> gravity{0.0, -1.0, 0.0};
  ContactLaw particle_law;                 // particle–particle and particle–base (μp)
  ContactLaw wall_law;                     // particle–sidewall (μpw)
  double dt = 1e-4;
  double skin = 0.2;                       // Verlet skin (d)
  double density = io::kParticleDensity;   // ρp
};

// The scene's model, untilted (gravity normal to the base).
Model model_from_scene(const io::Scene& scene);
// g = (sin β, −cos β, 0) for inclination β in radians.
std::array<double, 3> gravity_at_inclination(double beta);

struct Energy {
  double translational = 0.0;  // Σ ½ m v²
  double rotational = 0.0;     // Σ ½ I ω²
  double gravitational = 0.0;  // Σ −m g·x (a potential only when g_x = 0, x being periodic)
  double elastic = 0.0;        // Σ ½ kn δ² + ½ kt |Δs|² over touching contacts
  double total() const { return translational + rotational + gravitational + elastic; }
};

// What the progress callback receives.
struct Progress {
  std::string stage;                    // "settling", "flowing", ...
  double time = 0.0;                    // simulated time
  double end_time = 0.0;                // the time the current advance() stops at
  double particle_steps_per_second = 0.0;  // over the current advance()
  double eta_seconds = 0.0;             // wall time left in the current advance()
  double kinetic_energy = 0.0;          // Σ ½ m v² + ½ I ω² (all flowing particles)
  double flow_rate = 0.0;               // mass flow rate Q = Σ m v_x / Lx
};
using ProgressCallback = std::function<void(const Progress&)>;

class Simulation {
 public:
  // A simulation of the given particles (ids 0 … N−1) on the given base.
  Simulation(const Model& model, ParticleState particles, BumpyBase base, int threads = 1);
  // The scene's channel: base from the seed, N particles inserted above it, untilted.
  static Simulation channel(const io::Scene& scene, int threads = 1);

  // Advances n steps.
  void step(std::int64_t n = 1);
  // Advances to time() + duration (rounded to whole steps), calling sample(*this) every
  // sample_interval of simulated time (0: never) and progress every progress_interval wall
  // seconds (and once at the end).
  void advance(double duration, const std::string& stage, const ProgressCallback& progress = {},
               double progress_interval = 1.0, double sample_interval = 0.0,
               const std::function<void(const Simulation&)>& sample = {});

  void set_gravity(const std::array<double, 3>& g) { model_.gravity = g; }
  // Changes the model (e.g. a softer law while settling); the skin and walls' friction kind
  // must not change (the sidewall histories are kept only for frictional walls).
  void set_model(const Model& model);
  void set_threads(int threads);

  double time() const { return time_; }
  std::int64_t step_count() const { return steps_; }
  int threads() const { return threads_; }
  const Model& model() const { return model_; }
  const ParticleState& particles() const { return state_; }
  const BumpyBase& base() const { return base_; }
  const NeighbourList& neighbours() const { return list_; }
  std::mt19937_64& rng() { return rng_; }

  Energy energy() const;
  double kinetic_energy() const;  // translational + rotational
  double flow_rate() const;       // Σ m v_x / Lx

  // Mutable access for tests and set-up (call before stepping; rebuilds on the next step).
  ParticleState& mutable_particles() { return state_; }
  void invalidate_neighbours() { list_valid_ = false; }

  // Checkpoint support (checkpoint.cpp): the complete state, restored exactly.
  Simulation(const Model& model, ParticleState particles, BumpyBase base, NeighbourList list,
             double time, std::int64_t steps, const std::string& rng_state, int threads);
  std::string rng_state() const;

 private:
  void run_steps(std::int64_t n);
  void rebuild();
  template <bool kFriction, bool kWallFriction>
  void forces(std::int32_t first_layer, std::int32_t end_layer);

  Model model_;
  ParticleState state_;
  BumpyBase base_;
  NeighbourList list_;
  bool list_valid_ = false;
  std::string unstable_;  // why the last rebuild refused the state ("" = it did not)
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  int threads_ = 1;
  std::mt19937_64 rng_;
  std::vector<double> max_displacement_sq_;   // per thread
};

}  // namespace granflow::dem
