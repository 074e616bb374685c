#include "granflow/dem/checkpoint.hpp"

#include <algorithm>

#include "granflow/io/atomic_file.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/standard_groups.hpp"

namespace granflow::dem {
namespace {

void write_law(io::Hdf5Writer& out, const std::string& group, const ContactLaw& law) {
  out.attribute(group, "kn", law.kn);
  out.attribute(group, "kt", law.kt);
  out.attribute(group, "damping_factor", law.damping_factor);
  out.attribute(group, "gamma_t_over_gamma_n", law.gamma_t_over_gamma_n);
  out.attribute(group, "mu", law.mu);
}

ContactLaw read_law(const io::Hdf5Reader& in, const std::string& group) {
  ContactLaw law;
  law.kn = in.read_number(group, "kn");
  law.kt = in.read_number(group, "kt");
  law.damping_factor = in.read_number(group, "damping_factor");
  law.gamma_t_over_gamma_n = in.read_number(group, "gamma_t_over_gamma_n");
  law.mu = in.read_number(group, "mu");
  return law;
}

std::vector<std::int64_t> widen(const std::vector<std::int32_t>& v) { return {v.begin(), v.end()}; }
std::vector<std::int32_t> narrow(const std::vector<std::int64_t>& v) {
  std::vector<std::int32_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<std::int32_t>(v[i]);
  return out;
}

// Whether the layers cover the particles in order and every pair's partner lies in its owner's
// layer or the next (what lets threads on neighbouring runs of layers share only one layer).
bool layers_hold_the_pairs(const NeighbourList& n, std::size_t count) {
  const std::vector<std::int32_t>& l = n.layer_begin;
  if (l.size() < 2 || l.front() != 0 || static_cast<std::size_t>(l.back()) != count || !std::is_sorted(l.begin(), l.end()))
    return false;
  for (std::size_t layer = 0; layer + 1 < l.size(); ++layer) {
    const std::int32_t lowest = l[layer], highest = l[std::min(layer + 2, l.size() - 1)];
    for (std::int32_t a = n.pair_offset[static_cast<std::size_t>(l[layer])]; a < n.pair_offset[static_cast<std::size_t>(l[layer + 1])]; ++a)
      if (n.pairs[static_cast<std::size_t>(a)].j < lowest || n.pairs[static_cast<std::size_t>(a)].j >= highest) return false;
  }
  return true;
}

// The particle arrays by name, for writing and reading alike.
template <class State, class Visit>
void for_each_array(State& s, Visit&& visit) {
  visit("x", s.x), visit("y", s.y), visit("z", s.z);
  visit("vx", s.vx), visit("vy", s.vy), visit("vz", s.vz);
  visit("wx", s.wx), visit("wy", s.wy), visit("wz", s.wz);
  visit("fx", s.fx), visit("fy", s.fy), visit("fz", s.fz);
  visit("tx", s.tx), visit("ty", s.ty), visit("tz", s.tz);
  visit("radius", s.radius), visit("mass", s.mass), visit("inv_mass", s.inv_mass), visit("inv_inertia", s.inv_inertia);
  visit("wall_lo_shear", s.wall_lo_shear), visit("wall_hi_shear", s.wall_hi_shear);
}

}  // namespace

void write_checkpoint(const std::string& path, const Simulation& sim, const CheckpointExtras& extras) {
  io::write_atomically(path, [&](const std::string& temporary) {
    io::Hdf5Writer out(temporary, kCheckpointFormat, kCheckpointVersion);
    const Model& m = sim.model();
    out.attribute("/model", "length", m.length);
    out.attribute("/model", "width", m.width);
    out.attribute("/model", "gravity_x", m.gravity[0]);
    out.attribute("/model", "gravity_y", m.gravity[1]);
    out.attribute("/model", "gravity_z", m.gravity[2]);
    out.attribute("/model", "dt", m.dt);
    out.attribute("/model", "skin", m.skin);
    out.attribute("/model", "density", m.density);
    write_law(out, "/model/particle_law", m.particle_law);
    write_law(out, "/model/wall_law", m.wall_law);

    const ParticleState& s = sim.particles();
    for_each_array(s, [&](const char* name, const std::vector<double>& a) { out.write(std::string("/particles/") + name, a); });
    out.write("/particles/id", s.id);

    const BumpyBase& b = sim.base();
    out.write("/base/x", b.x), out.write("/base/y", b.y), out.write("/base/z", b.z);
    out.attribute("/base", "radius", b.radius);
    out.attribute("/base", "bed_packing_fraction", b.bed_packing_fraction);
    out.attribute("/base", "slice_packing_fraction", b.slice_packing_fraction);

    const NeighbourList& n = sim.neighbours();
    std::vector<std::int64_t> pj, pimage, bk, bimage;
    std::vector<double> pshear, bshear, pmass;
    for (const PairEntry& e : n.pairs) {
      pj.push_back(e.j), pimage.push_back(e.image), pmass.push_back(e.sqrt_m_eff);
      pshear.insert(pshear.end(), e.shear, e.shear + 3);
    }
    for (const BaseEntry& e : n.base_pairs) {
      bk.push_back(e.k), bimage.push_back(e.image);
      bshear.insert(bshear.end(), e.shear, e.shear + 3);
    }
    out.write("/neighbours/pair_offset", widen(n.pair_offset));
    out.write("/neighbours/pair_j", pj);
    out.write("/neighbours/pair_image", pimage);
    out.write("/neighbours/pair_shear", pshear, 3);
    out.write("/neighbours/pair_sqrt_m_eff", pmass);
    out.write("/neighbours/base_offset", widen(n.base_offset));
    out.write("/neighbours/base_k", bk);
    out.write("/neighbours/base_image", bimage);
    out.write("/neighbours/base_shear", bshear, 3);
    out.write("/neighbours/layer_begin", widen(n.layer_begin));
    out.write("/neighbours/x0", n.x0), out.write("/neighbours/y0", n.y0), out.write("/neighbours/z0", n.z0);
    out.attribute("/neighbours", "skin", n.skin);
    out.attribute("/neighbours", "builds", n.builds);

    out.attribute("/run", "time", sim.time());
    out.attribute("/run", "steps", sim.step_count());
    out.attribute("/run", "rng_state", sim.rng_state());
    out.attribute("/run", "threads", static_cast<std::int64_t>(sim.threads()));
    out.attribute("/run/labels", "count", static_cast<std::int64_t>(extras.labels.size()));
    for (const auto& [key, value] : extras.labels) out.attribute("/run/labels", key, value);
    if (extras.scene) io::write_scene_group(out, *extras.scene);
    if (extras.provenance) io::write_provenance_group(out, *extras.provenance);
    if (extras.write_more) extras.write_more(out);
    out.close();
  });
}

LoadedCheckpoint read_checkpoint(const std::string& path, int threads) {
  io::Hdf5Reader in(path, kCheckpointFormat, kCheckpointVersion);
  Model m;
  m.length = in.read_number("/model", "length");
  m.width = in.read_number("/model", "width");
  m.gravity = {in.read_number("/model", "gravity_x"), in.read_number("/model", "gravity_y"),
               in.read_number("/model", "gravity_z")};
  m.dt = in.read_number("/model", "dt");
  m.skin = in.read_number("/model", "skin");
  m.density = in.read_number("/model", "density");
  m.particle_law = read_law(in, "/model/particle_law");
  m.wall_law = read_law(in, "/model/wall_law");

  ParticleState s;
  for_each_array(s, [&](const char* name, std::vector<double>& a) { a = in.read_doubles(std::string("/particles/") + name); });
  s.id = in.read_integers("/particles/id");
  const std::size_t count = s.x.size();
  for_each_array(s, [&](const char* name, std::vector<double>& a) {
    const std::string key(name);
    const std::size_t expected = key.find("shear") != std::string::npos ? (a.empty() ? 0 : 3 * count) : count;
    if (a.size() != expected) throw Error(path + ": checkpoint array /particles/" + key + " has the wrong length");
  });
  if (s.id.size() != count) throw Error(path + ": checkpoint array /particles/id has the wrong length");

  BumpyBase b;
  b.x = in.read_doubles("/base/x"), b.y = in.read_doubles("/base/y"), b.z = in.read_doubles("/base/z");
  b.radius = in.read_number("/base", "radius");
  b.bed_packing_fraction = in.read_number("/base", "bed_packing_fraction");
  b.slice_packing_fraction = in.read_number("/base", "slice_packing_fraction");

  NeighbourList n;
  n.pair_offset = narrow(in.read_integers("/neighbours/pair_offset"));
  const auto pj = in.read_integers("/neighbours/pair_j"), pimage = in.read_integers("/neighbours/pair_image");
  const auto pshear = in.read_doubles("/neighbours/pair_shear");
  const auto pmass = in.read_doubles("/neighbours/pair_sqrt_m_eff");
  n.base_offset = narrow(in.read_integers("/neighbours/base_offset"));
  const auto bk = in.read_integers("/neighbours/base_k"), bimage = in.read_integers("/neighbours/base_image");
  const auto bshear = in.read_doubles("/neighbours/base_shear");
  if (n.pair_offset.size() != count + 1 || n.base_offset.size() != count + 1 || pimage.size() != pj.size() ||
      pshear.size() != 3 * pj.size() || pmass.size() != pj.size() || bimage.size() != bk.size() || bshear.size() != 3 * bk.size() ||
      static_cast<std::size_t>(n.pair_offset.back()) != pj.size() ||
      static_cast<std::size_t>(n.base_offset.back()) != bk.size())
    throw Error(path + ": checkpoint neighbour list is inconsistent");
  // The pairs index the particles and the base spheres: out of range the force loop would read
  // past the arrays.
  auto indices_below = [](const std::vector<std::int64_t>& v, std::size_t limit) {
    return std::all_of(v.begin(), v.end(), [limit](std::int64_t j) { return j >= 0 && std::uint64_t(j) < limit; });
  };
  if (b.y.size() != b.x.size() || b.z.size() != b.x.size() || !indices_below(pj, count) ||
      !indices_below(bk, b.x.size()) || n.pair_offset.front() != 0 || n.base_offset.front() != 0 ||
      !std::is_sorted(n.pair_offset.begin(), n.pair_offset.end()) ||
      !std::is_sorted(n.base_offset.begin(), n.base_offset.end()))
    throw Error(path + ": checkpoint neighbour list or base is inconsistent");
  for (std::size_t a = 0; a < pj.size(); ++a)
    n.pairs.push_back({static_cast<std::int32_t>(pj[a]), static_cast<std::int32_t>(pimage[a]), pmass[a],
                       {pshear[3 * a], pshear[3 * a + 1], pshear[3 * a + 2]}});
  for (std::size_t a = 0; a < bk.size(); ++a)
    n.base_pairs.push_back({static_cast<std::int32_t>(bk[a]), static_cast<std::int32_t>(bimage[a]),
                            {bshear[3 * a], bshear[3 * a + 1], bshear[3 * a + 2]}});
  // The layers of cells. A checkpoint written before the list had them (it has per-thread
  // ranges instead) gets a new list at its first step, its histories carried over by id.
  if (in.has("/neighbours/layer_begin")) {
    n.layer_begin = narrow(in.read_integers("/neighbours/layer_begin"));
    if (!layers_hold_the_pairs(n, count)) throw Error(path + ": checkpoint cell layers are inconsistent");
  }
  n.x0 = in.read_doubles("/neighbours/x0"), n.y0 = in.read_doubles("/neighbours/y0"), n.z0 = in.read_doubles("/neighbours/z0");
  n.skin = in.read_number("/neighbours", "skin");
  n.builds = in.read_integer("/neighbours", "builds");

  const double time = in.read_number("/run", "time");
  const std::int64_t steps = in.read_integer("/run", "steps");
  const std::string rng = in.read_string("/run", "rng_state");
  RunLabels labels;
  for (const std::string& key : in.attribute_names("/run/labels"))
    if (key != "count") labels[key] = in.read_string("/run/labels", key);
  std::optional<io::Scene> scene;
  if (in.has("/scene")) scene = io::read_scene_group(in);
  try {  // the state's own checks (the random-number state, the particle ids) name the file here
    return {Simulation(m, std::move(s), std::move(b), std::move(n), time, steps, rng, threads), std::move(scene),
            std::move(labels)};
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

}  // namespace granflow::dem
