// The DEM time loop: velocity Verlet, neighbour rebuilds, and the force loop over pairs, base
// spheres and sidewalls, threaded over runs of the neighbour list's layers of cells.
#include "granflow/dem/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "granflow/dem/particle_insertion.hpp"
#include "granflow/dem/team_wait.hpp"
#include "granflow/io/error.hpp"

namespace granflow::dem {

Model model_from_scene(const io::Scene& scene) {
  Model m;
  m.length = scene.channel.length;
  m.width = scene.channel.width;
  m.gravity = {0.0, -1.0, 0.0};
  const auto& p = scene.particles;
  m.particle_law.kn = p.kn;
  m.particle_law.kt = p.kn * p.kt_over_kn;
  m.particle_law.damping_factor = restitution_damping_factor(p.restitution);
  m.particle_law.gamma_t_over_gamma_n = p.gamma_t_over_gamma_n;
  m.particle_law.mu = p.friction;
  m.wall_law = m.particle_law;
  m.wall_law.mu = scene.channel.wall_friction;
  m.dt = scene.run.dt;
  m.density = io::kParticleDensity;
  return m;
}

std::array<double, 3> gravity_at_inclination(double beta) { return {std::sin(beta), -std::cos(beta), 0.0}; }

Simulation::Simulation(const Model& model, ParticleState particles, BumpyBase base, int threads)
    : model_(model), state_(std::move(particles)), base_(std::move(base)) {
  if (model_.wall_law.mu > 0.0) {
    state_.wall_lo_shear.assign(3 * state_.size(), 0.0);
    state_.wall_hi_shear.assign(3 * state_.size(), 0.0);
  } else {
    state_.wall_lo_shear.clear();
    state_.wall_hi_shear.clear();
  }
  set_threads(threads);
}

Simulation::Simulation(const Model& model, ParticleState particles, BumpyBase base, NeighbourList list, double time,
                       std::int64_t steps, const std::string& rng_state, int threads)
    : model_(model),
      state_(std::move(particles)),
      base_(std::move(base)),
      list_(std::move(list)),
      list_valid_(!list_.layer_begin.empty()),  // a list without layers is rebuilt on the first step
      time_(time),
      steps_(steps) {
  std::istringstream in(rng_state);
  in >> rng_;
  if (!in) throw Error("unreadable random-number state");  // the checkpoint reader names the file
  set_threads(threads);
}

Simulation Simulation::channel(const io::Scene& scene, int threads) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(scene.run.seed));
  BumpyBase base = make_bumpy_base(scene.channel.length, scene.channel.width, scene.channel.base_thickness,
                                   scene.particles.diameter, rng);
  ParticleState particles = insert_particles(scene, base, rng);
  Simulation sim(model_from_scene(scene), std::move(particles), std::move(base), threads);
  sim.rng_ = rng;
  return sim;
}

void Simulation::set_threads(int threads) {
  omp_set_dynamic(0);  // the team must have exactly threads_ members (one work range each)
  threads_ = threads > 0 ? threads : omp_get_max_threads();
  max_displacement_sq_.assign(static_cast<std::size_t>(threads_), 0.0);
  if (list_valid_) list_.split_work(threads_);
}

void Simulation::set_model(const Model& model) {
  if ((model.wall_law.mu > 0.0) != (model_.wall_law.mu > 0.0) || model.skin != model_.skin)
    throw Error("set_model: the wall friction kind and the skin cannot change during a run", ErrorKind::internal);
  model_ = model;
}

std::string Simulation::rng_state() const {
  std::ostringstream out;
  out << rng_;
  return out.str();
}

namespace {

// Why the state cannot be integrated on, or "" — checked at each neighbour-list rebuild (every
// few dozen steps of a stable run; O(N), never in the force loop): a non-finite position or
// velocity, a centre past a sidewall or below the base (the particle left the box), or a speed
// that crosses half the Verlet skin in one step (the kinetic energy has exploded: contacts would
// be missed and the next cell grid would grow without bound).
std::string instability(const ParticleState& s, const BumpyBase& base, const Model& m, double time) {
  double bottom = -INFINITY;
  if (base.size() > 0) bottom = *std::min_element(base.y.begin(), base.y.end()) - base.radius;
  const double max_speed = 0.5 * m.skin / m.dt;
  auto where = [&](std::size_t i, const char* what) {
    std::ostringstream text;
    text << "dem: the run became unstable at t = " << time << ": particle " << s.id[i] << " at (" << s.x[i] << ", "
         << s.y[i] << ", " << s.z[i] << ") with velocity (" << s.vx[i] << ", " << s.vy[i] << ", " << s.vz[i] << ") "
         << what << "; reduce run.dt (" << m.dt << ") or particles.kn";
    return text.str();
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double v2 = s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i];
    if (!std::isfinite(s.x[i] + s.y[i] + s.z[i] + v2)) return where(i, "is not finite");
    if (std::abs(s.z[i]) > 0.5 * m.width) return where(i, "has left the channel through a sidewall");
    if (s.y[i] < bottom) return where(i, "has fallen through the base");
    if (v2 > max_speed * max_speed) return where(i, "crosses half the Verlet skin in one step (exploding kinetic energy)");
  }
  return "";
}

// The integrator's loops over particles [begin, end) of one thread (velocity Verlet):
//   kSecond: gravity added to the contact forces, F += m g, and the second half kick
//            v += ½dt F/m, ω += ½dt τ/I;
//   kFirst:  the next step's first half kick with the same F, τ, the drift x += dt v, the
//            end-of-step prediction for the dashpots v* = v + ½dt F/m, ω* = ω + ½dt τ/I, and the
//            forces zeroed for the next step's contacts; returns max |x − x0|² (else 0).
// Each particle's operations come in the same order whether the two are fused or not, so how
// the steps are batched never changes a result. One loop of independent iterations over the
// arrays, which the compiler vectorises (the arrays never alias: restrict pointers to each, taken
// at every call since a rebuild re-sorts and reallocates them).
template <bool kSecond, bool kFirst>
double kick(ParticleState& s, const NeighbourList& list, std::size_t begin, std::size_t end, double dt,
            const std::array<double, 3>& g) {
  double* __restrict x = s.x.data();
  double* __restrict y = s.y.data();
  double* __restrict z = s.z.data();
  double* __restrict vx = s.vx.data();
  double* __restrict vy = s.vy.data();
  double* __restrict vz = s.vz.data();
  double* __restrict wx = s.wx.data();
  double* __restrict wy = s.wy.data();
  double* __restrict wz = s.wz.data();
  double* __restrict px = s.px.data();
  double* __restrict py = s.py.data();
  double* __restrict pz = s.pz.data();
  double* __restrict qx = s.qx.data();
  double* __restrict qy = s.qy.data();
  double* __restrict qz = s.qz.data();
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  double* __restrict fz = s.fz.data();
  double* __restrict tx = s.tx.data();
  double* __restrict ty = s.ty.data();
  double* __restrict tz = s.tz.data();
  const double* __restrict mass = s.mass.data();
  const double* __restrict inv_mass = s.inv_mass.data();
  const double* __restrict inv_inertia = s.inv_inertia.data();
  const double* __restrict x0 = list.x0.data();
  const double* __restrict y0 = list.y0.data();
  const double* __restrict z0 = list.z0.data();
  const double half_dt = 0.5 * dt, gx = g[0], gy = g[1], gz = g[2];
  double max_sq = 0.0;
#pragma omp simd reduction(max : max_sq)
  for (std::size_t i = begin; i < end; ++i) {
    const double a = half_dt * inv_mass[i], b = half_dt * inv_inertia[i];
    double fxi = fx[i], fyi = fy[i], fzi = fz[i];
    const double txi = tx[i], tyi = ty[i], tzi = tz[i];
    double vxi = vx[i], vyi = vy[i], vzi = vz[i], wxi = wx[i], wyi = wy[i], wzi = wz[i];
    if constexpr (kSecond) {
      const double m = mass[i];
      fxi += m * gx, fyi += m * gy, fzi += m * gz;
      vxi += a * fxi, vyi += a * fyi, vzi += a * fzi;
      wxi += b * txi, wyi += b * tyi, wzi += b * tzi;
    }
    if constexpr (kFirst) {
      vxi += a * fxi, vyi += a * fyi, vzi += a * fzi;
      wxi += b * txi, wyi += b * tyi, wzi += b * tzi;
      const double xi = x[i] + dt * vxi, yi = y[i] + dt * vyi, zi = z[i] + dt * vzi;
      x[i] = xi, y[i] = yi, z[i] = zi;
      px[i] = vxi + a * fxi, py[i] = vyi + a * fyi, pz[i] = vzi + a * fzi;
      qx[i] = wxi + b * txi, qy[i] = wyi + b * tyi, qz[i] = wzi + b * tzi;
      fx[i] = fy[i] = fz[i] = tx[i] = ty[i] = tz[i] = 0.0;
      const double ex = xi - x0[i], ey = yi - y0[i], ez = zi - z0[i];
      max_sq = std::max(max_sq, ex * ex + ey * ey + ez * ez);
    } else {
      fx[i] = fxi, fy[i] = fyi, fz[i] = fzi;  // the last step's forces, gravity included
    }
    vx[i] = vxi, vy[i] = vyi, vz[i] = vzi, wx[i] = wxi, wy[i] = wyi, wz[i] = wzi;
  }
  return max_sq;
}

}  // namespace

void Simulation::rebuild() {
  unstable_ = instability(state_, base_, model_, time_);
  if (!unstable_.empty()) return;  // run_steps ends the batch and throws
  list_.build(state_, base_, model_.length, model_.width, model_.skin, threads_);
  list_valid_ = true;
}

// Contact forces of the layers [first_layer, end_layer), added to the force arrays (zeroed by
// the integrator): on the layers' particles and on their partners.
template <bool kFriction, bool kWallFriction>
void Simulation::forces(std::int32_t first_layer, std::int32_t end_layer) {
  double* __restrict fx = state_.fx.data();
  double* __restrict fy = state_.fy.data();
  double* __restrict fz = state_.fz.data();
  double* __restrict tx = state_.tx.data();
  double* __restrict ty = state_.ty.data();
  double* __restrict tz = state_.tz.data();
  const double* x = state_.x.data();
  const double* y = state_.y.data();
  const double* z = state_.z.data();
  const double* vx = state_.vx.data();
  const double* vy = state_.vy.data();
  const double* vz = state_.vz.data();
  const double* wx = state_.wx.data();
  const double* wy = state_.wy.data();
  const double* wz = state_.wz.data();
  const double* px = state_.px.data();
  const double* py = state_.py.data();
  const double* pz = state_.pz.data();
  const double* qx = state_.qx.data();
  const double* qy = state_.qy.data();
  const double* qz = state_.qz.data();
  const double* rad = state_.radius.data();
  const double* mass = state_.mass.data();  // for √m_i against walls and base
  const std::int32_t* offset = list_.pair_offset.data();
  PairEntry* pairs = list_.pairs.data();
  const std::int32_t* base_offset = list_.base_offset.data();
  BaseEntry* base_pairs = list_.base_pairs.data();
  const double* bx = base_.x.data();
  const double* by = base_.y.data();
  const double* bz = base_.z.data();
  const double base_radius = base_.radius;
  double* wall_lo = state_.wall_lo_shear.data();
  double* wall_hi = state_.wall_hi_shear.data();
  const double Lx = model_.length, half_width = 0.5 * model_.width, dt = model_.dt;
  const ContactLaw law = model_.particle_law;
  const ContactLaw wall_law = model_.wall_law;
  const std::int32_t begin = list_.layer_begin[static_cast<std::size_t>(first_layer)];
  const std::int32_t end = list_.layer_begin[static_cast<std::size_t>(end_layer)];

  for (std::int32_t i = begin; i < end; ++i) {
    const double xi = x[i], yi = y[i], zi = z[i];
    const double vxi = vx[i], vyi = vy[i], vzi = vz[i];
    const double ri = rad[i], sqrt_mi = std::sqrt(mass[i]);
    const double rwx = ri * wx[i], rwy = ri * wy[i], rwz = ri * wz[i];
    const double pxi = px[i], pyi = py[i], pzi = pz[i];
    const double rqx = ri * qx[i], rqy = ri * qy[i], rqz = ri * qz[i];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, txi = 0.0, tyi = 0.0, tzi = 0.0;

    // Particle pairs (half list: the force on j is the opposite).
    for (std::int32_t a = offset[i]; a < offset[i + 1]; ++a) {
      PairEntry& e = pairs[a];
      const std::int32_t j = e.j;
      ContactGeometry g;
      g.dx = xi - x[j] - e.image * Lx;
      g.dy = yi - y[j];
      g.dz = zi - z[j];
      g.rsq = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz;
      g.radsum = ri + rad[j];
      if (g.rsq >= g.radsum * g.radsum) {
        if constexpr (kFriction) e.shear[0] = e.shear[1] = e.shear[2] = 0.0;  // not touching: no history
        continue;
      }
      const double rj = rad[j];
      g.vx = vxi - vx[j];
      g.vy = vyi - vy[j];
      g.vz = vzi - vz[j];
      g.wx = rwx + rj * wx[j];
      g.wy = rwy + rj * wy[j];
      g.wz = rwz + rj * wz[j];
      g.px = pxi - px[j];
      g.py = pyi - py[j];
      g.pz = pzi - pz[j];
      g.qx = rqx + rj * qx[j];
      g.qy = rqy + rj * qy[j];
      g.qz = rqz + rj * qz[j];
      g.sqrt_m_eff = e.sqrt_m_eff;
      const ContactForce c = l3_contact_force<kFriction>(law, g, dt, e.shear, true);
      fxi += c.fx, fyi += c.fy, fzi += c.fz;
      fx[j] -= c.fx, fy[j] -= c.fy, fz[j] -= c.fz;
      if constexpr (kFriction) {
        txi -= ri * c.tx, tyi -= ri * c.ty, tzi -= ri * c.tz;
        tx[j] -= rj * c.tx, ty[j] -= rj * c.ty, tz[j] -= rj * c.tz;
      }
    }

    // Base spheres (fixed: infinite mass, at rest, m_eff = m_i).
    for (std::int32_t a = base_offset[i]; a < base_offset[i + 1]; ++a) {
      BaseEntry& e = base_pairs[a];
      const std::size_t k = static_cast<std::size_t>(e.k);
      ContactGeometry g;
      g.dx = xi - bx[k] - e.image * Lx;
      g.dy = yi - by[k];
      g.dz = zi - bz[k];
      g.rsq = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz;
      g.radsum = ri + base_radius;
      if (g.rsq >= g.radsum * g.radsum) {
        if constexpr (kFriction) e.shear[0] = e.shear[1] = e.shear[2] = 0.0;
        continue;
      }
      g.vx = vxi, g.vy = vyi, g.vz = vzi;
      g.wx = rwx, g.wy = rwy, g.wz = rwz;
      g.px = pxi, g.py = pyi, g.pz = pzi;
      g.qx = rqx, g.qy = rqy, g.qz = rqz;
      g.sqrt_m_eff = sqrt_mi;
      const ContactForce c = l3_contact_force<kFriction>(law, g, dt, e.shear, true);
      fxi += c.fx, fyi += c.fy, fzi += c.fz;
      if constexpr (kFriction) txi -= ri * c.tx, tyi -= ri * c.ty, tzi -= ri * c.tz;
    }

    // Sidewalls: planes z = ∓Lz/2, normal +z (lower) and −z (upper); only touching particles.
    for (int side = 0; side < 2; ++side) {
      const double h = side == 0 ? zi + half_width : half_width - zi;  // distance to the plane
      double* shear = nullptr;
      if constexpr (kWallFriction)
        shear = (side == 0 ? wall_lo : wall_hi) + 3 * static_cast<std::size_t>(i);
      if (h >= ri) {
        if constexpr (kWallFriction) shear[0] = shear[1] = shear[2] = 0.0;
        continue;
      }
      ContactGeometry g;
      g.dx = 0.0, g.dy = 0.0, g.dz = side == 0 ? h : -h;
      g.rsq = h * h;
      g.radsum = ri;
      g.vx = vxi, g.vy = vyi, g.vz = vzi;
      g.wx = rwx, g.wy = rwy, g.wz = rwz;
      g.px = pxi, g.py = pyi, g.pz = pzi;
      g.qx = rqx, g.qy = rqy, g.qz = rqz;
      g.sqrt_m_eff = sqrt_mi;
      const ContactForce c = l3_contact_force<kWallFriction>(wall_law, g, dt, shear, true);
      fxi += c.fx, fyi += c.fy, fzi += c.fz;
      if constexpr (kWallFriction) txi -= ri * c.tx, tyi -= ri * c.ty, tzi -= ri * c.tz;
    }

    fx[i] += fxi, fy[i] += fyi, fz[i] += fzi;
    tx[i] += txi, ty[i] += tyi, tz[i] += tzi;
  }
}

void Simulation::step(std::int64_t n) {
  if (n > 0) run_steps(n);
}

void Simulation::run_steps(std::int64_t n) {
  const std::size_t count = state_.size();
  if (!list_valid_) rebuild();
  if (!unstable_.empty()) throw Error(unstable_);
  for (auto* a : {&state_.px, &state_.py, &state_.pz, &state_.qx, &state_.qy, &state_.qz})
    if (a->size() != count) a->assign(count, 0.0);
  const double dt = model_.dt;
  const std::array<double, 3> gravity = model_.gravity;
  const double limit_sq = 0.25 * model_.skin * model_.skin;
  const bool friction = model_.particle_law.mu > 0.0;
  const bool wall_friction = model_.wall_law.mu > 0.0;

  // The team's barrier and flags wait by spinning briefly and then sleeping (team_wait.hpp), so
  // that a team on a machine shared with other work neither gives its cores away at every wait
  // nor burns the time slice a descheduled partner needs (OpenMP's default barrier spins far
  // longer: 10× slower with 2 threads on 2 busy cores).
  std::optional<TeamBarrier> sync;
  // first_done[t]: the last step (counted from 1 in this batch) whose forces of thread t's first
  // layer are summed; padded to a cache line each.
  struct alignas(64) StepFlag {
    std::atomic<std::int64_t> step{0};
  };
  const std::unique_ptr<StepFlag[]> first_done(new StepFlag[static_cast<std::size_t>(threads_)]);

#pragma omp parallel num_threads(threads_)
  {
#pragma omp single
    sync.emplace(omp_get_num_threads());
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();
    // This thread's static range, for integration.
    const std::size_t begin = count * static_cast<std::size_t>(t) / static_cast<std::size_t>(team);
    const std::size_t end = count * (static_cast<std::size_t>(t) + 1) / static_cast<std::size_t>(team);
    // The first step's kick; later ones are fused with the previous step's second kick below.
    double max_sq = kick<false, true>(state_, list_, begin, end, dt, gravity);
    for (std::int64_t step_index = 0; step_index < n; ++step_index) {
      max_displacement_sq_[static_cast<std::size_t>(t)] = max_sq;
      if (team > 1) sync->arrive_and_wait();
      bool rebuild_now = false;
      for (int u = 0; u < team; ++u) rebuild_now = rebuild_now || max_displacement_sq_[static_cast<std::size_t>(u)] > limit_sq;
      if (rebuild_now) {
        if (t == 0) rebuild();
        if (team > 1) sync->arrive_and_wait();
        if (!unstable_.empty()) break;  // every thread sees it after the barrier
      }
      // Contact forces, added straight to the force arrays. Thread t works on its run of layers
      // (neighbour_list.hpp); the particles it shares with the next thread are those of that
      // thread's first layer, which its own last layer writes to as partners. So each thread sums
      // its first layer first and says so, and sums its last layer only once the next thread has
      // said so (it has then long finished it); a thread of one layer waits before it, and the
      // last thread never waits. Every particle's forces are summed in one order for a given
      // thread count. The forces were zeroed by the kick before the barrier above.
      {
        auto contacts = [&](std::int32_t first_layer, std::int32_t end_layer) {
          if (first_layer >= end_layer) return;
          if (friction) {
            if (wall_friction) forces<true, true>(first_layer, end_layer);
            else forces<true, false>(first_layer, end_layer);
          } else {
            if (wall_friction) forces<false, true>(first_layer, end_layer);
            else forces<false, false>(first_layer, end_layer);
          }
        };
        const std::int64_t this_step = step_index + 1;
        auto say_first_done = [&] {
          first_done[t].step.store(this_step, std::memory_order_release);
          first_done[t].step.notify_all();
        };
        auto wait_for_next = [&] {
          if (t + 1 < team) wait_until_at_least(first_done[t + 1].step, this_step);
        };
        const std::int32_t first = list_.thread_layers[static_cast<std::size_t>(t)];
        const std::int32_t end_layer = list_.thread_layers[static_cast<std::size_t>(t) + 1];
        if (end_layer - first >= 2) {
          contacts(first, first + 1);
          say_first_done();
          contacts(first + 1, end_layer - 1);
          wait_for_next();
          contacts(end_layer - 1, end_layer);
        } else {
          wait_for_next();
          contacts(first, end_layer);
          say_first_done();
        }
        if (team > 1) sync->arrive_and_wait();
      }
      // Gravity, the second half kick, and (except after the batch's last step) the next step's
      // first kick and drift.
      max_sq = step_index + 1 < n ? kick<true, true>(state_, list_, begin, end, dt, gravity)
                                   : kick<true, false>(state_, list_, begin, end, dt, gravity);
    }
  }
  if (!unstable_.empty()) throw Error(unstable_);
  // Step by step, so that the time does not depend on how the steps were batched.
  for (std::int64_t k = 0; k < n; ++k) time_ += dt;
  steps_ += n;
}

void Simulation::advance(double duration, const std::string& stage, const ProgressCallback& progress,
                         double progress_interval, double sample_interval,
                         const std::function<void(const Simulation&)>& sample) {
  using Clock = std::chrono::steady_clock;
  const double dt = model_.dt;
  const std::int64_t total = static_cast<std::int64_t>(std::llround(duration / dt));
  const std::int64_t first_step = steps_;
  const std::int64_t last_step = steps_ + total;
  const double end_time = time_ + static_cast<double>(total) * dt;
  const std::int64_t sample_every =
      sample_interval > 0.0 ? std::max<std::int64_t>(1, std::llround(sample_interval / dt)) : 0;
  const auto start = Clock::now();
  auto last_report = start;
  auto report = [&] {
    if (!progress) return;
    Progress p;
    p.stage = stage;
    p.time = time_;
    p.end_time = end_time;
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const double done = static_cast<double>(steps_ - first_step);
    p.particle_steps_per_second = wall > 0.0 ? done * static_cast<double>(state_.size()) / wall : 0.0;
    p.eta_seconds = done > 0.0 ? wall * static_cast<double>(last_step - steps_) / done : 0.0;
    p.kinetic_energy = kinetic_energy();
    p.flow_rate = flow_rate();
    progress(p);
  };
  // Batches end at samples and at least every ~0.05 wall seconds' worth of steps for progress.
  std::int64_t batch = 200;
  while (steps_ < last_step) {
    std::int64_t n = std::min(batch, last_step - steps_);
    if (sample_every > 0) n = std::min(n, sample_every - steps_ % sample_every);
    const auto batch_start = Clock::now();
    run_steps(n);
    const double batch_wall = std::chrono::duration<double>(Clock::now() - batch_start).count();
    if (batch_wall < 0.02) batch = std::min<std::int64_t>(batch * 2, 100000);
    if (batch_wall > 0.1 && batch > 1) batch /= 2;
    if (sample_every > 0 && steps_ % sample_every == 0 && sample) sample(*this);
    if (progress && std::chrono::duration<double>(Clock::now() - last_report).count() >= progress_interval) {
      report();
      last_report = Clock::now();
    }
  }
  report();
}

double Simulation::kinetic_energy() const {
  const Energy e = energy();
  return e.translational + e.rotational;
}

Energy Simulation::energy() const {
  Energy e;
  const ParticleState& s = state_;
  const auto& g = model_.gravity;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double m = s.mass[i];
    e.translational += 0.5 * m * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    e.rotational += 0.5 / s.inv_inertia[i] * (s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i]);
    e.gravitational -= m * (g[0] * s.x[i] + g[1] * s.y[i] + g[2] * s.z[i]);
  }
  // Springs of the touching contacts: ½ kn δ² + ½ kt |Δs|² (kt part only with friction).
  const double Lx = model_.length, half_width = 0.5 * model_.width;
  const ContactLaw& law = model_.particle_law;
  const ContactLaw& wall = model_.wall_law;
  auto spring = [](const ContactLaw& l, double delta, const double* shear, bool friction) {
    double u = 0.5 * l.kn * delta * delta;
    if (friction && shear) u += 0.5 * l.kt * (shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]);
    return u;
  };
  if (list_.pair_offset.size() != s.size() + 1) return e;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::int32_t a = list_.pair_offset[i]; a < list_.pair_offset[i + 1]; ++a) {
      const PairEntry& p = list_.pairs[static_cast<std::size_t>(a)];
      const std::size_t j = static_cast<std::size_t>(p.j);
      const double dx = s.x[i] - s.x[j] - p.image * Lx, dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz), delta = s.radius[i] + s.radius[j] - r;
      if (delta > 0.0) e.elastic += spring(law, delta, p.shear, law.mu > 0.0);
    }
    for (std::int32_t a = list_.base_offset[i]; a < list_.base_offset[i + 1]; ++a) {
      const BaseEntry& p = list_.base_pairs[static_cast<std::size_t>(a)];
      const std::size_t k = static_cast<std::size_t>(p.k);
      const double dx = s.x[i] - base_.x[k] - p.image * Lx, dy = s.y[i] - base_.y[k], dz = s.z[i] - base_.z[k];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz), delta = s.radius[i] + base_.radius - r;
      if (delta > 0.0) e.elastic += spring(law, delta, p.shear, law.mu > 0.0);
    }
    const double lo = s.radius[i] - (s.z[i] + half_width), hi = s.radius[i] - (half_width - s.z[i]);
    const bool wf = wall.mu > 0.0;
    if (lo > 0.0) e.elastic += spring(wall, lo, wf ? &s.wall_lo_shear[3 * i] : nullptr, wf);
    if (hi > 0.0) e.elastic += spring(wall, hi, wf ? &s.wall_hi_shear[3 * i] : nullptr, wf);
  }
  return e;
}

double Simulation::flow_rate() const {
  double momentum = 0.0;
  for (std::size_t i = 0; i < state_.size(); ++i) momentum += state_.mass[i] * state_.vx[i];
  return momentum / model_.length;
}

}  // namespace granflow::dem
