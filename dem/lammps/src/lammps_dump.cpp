#include "granflow/dem/lammps_dump.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <unordered_set>

#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A dump file read line by line, with the line number for messages.
class DumpLines {
 public:
  DumpLines(const std::string& path, std::int64_t offset, std::size_t first_line) : path_(path), line_(first_line - 1) {
    in_.open(path);
    if (!in_) throw Error(path + ": cannot open the dump file");
    in_.seekg(offset);
  }
  std::int64_t offset() { return static_cast<std::int64_t>(in_.tellg()); }
  bool next(std::string& text) {
    if (!std::getline(in_, text)) return false;
    ++line_;
    return true;
  }
  // The next line, which must exist (what: what the frame still needed).
  std::string expect(const std::string& what) {
    std::string text;
    if (!next(text)) throw Error(where() + ": truncated dump: the file ends where " + what + " should follow");
    return text;
  }
  std::string expect_item(const std::string& prefix) {
    std::string text = expect("\"" + prefix + "\"");
    if (text.rfind(prefix, 0) != 0) throw Error(where() + ": expected \"" + prefix + "\", found \"" + text + "\"");
    return text;
  }
  std::int64_t expect_integer(const std::string& what) {
    std::string text = expect(what);
    char* end = nullptr;
    errno = 0;
    long long v = std::strtoll(text.c_str(), &end, 10);
    const char* rest = end;
    while (*rest && std::isspace(static_cast<unsigned char>(*rest))) ++rest;
    if (errno != 0 || end == text.c_str() || *rest)
      throw Error(where() + ": expected " + what + " (an integer), found \"" + text + "\"");
    return v;
  }
  double expect_number(const std::string& what) {
    std::string text = expect(what);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    const char* rest = end;
    while (*rest && std::isspace(static_cast<unsigned char>(*rest))) ++rest;
    if (errno != 0 || end == text.c_str() || *rest || !std::isfinite(v))
      throw Error(where() + ": expected " + what + " (a finite number), found \"" + text + "\"");
    return v;
  }
  std::string where() const { return path_ + ":" + std::to_string(line_); }
  std::size_t line() const { return line_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::size_t line_;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    std::size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    if (j > i) words.push_back(text.substr(i, j - i));
    i = j;
  }
  return words;
}

// One frame's header up to its column names: kind, step, row count, columns.
struct FrameHeader {
  std::int64_t step = 0;
  std::int64_t rows = 0;
  LammpsDumpKind kind = LammpsDumpKind::particles;
  std::vector<std::string> columns;
};

// Reads the header whose "ITEM: TIMESTEP" line was just read.
FrameHeader read_header(DumpLines& lines) {
  FrameHeader h;
  h.step = lines.expect_integer("the timestep");
  const std::string count = lines.expect_item("ITEM: NUMBER OF ");
  h.kind = count == "ITEM: NUMBER OF ENTRIES" ? LammpsDumpKind::contacts : LammpsDumpKind::particles;
  if (count != "ITEM: NUMBER OF ATOMS" && count != "ITEM: NUMBER OF ENTRIES")
    throw Error(lines.where() + ": expected the number of atoms or entries, found \"" + count + "\"");
  h.rows = lines.expect_integer("the number of rows");
  if (h.rows < 0) throw Error(lines.where() + ": negative number of rows");
  lines.expect_item("ITEM: BOX BOUNDS");
  for (int k = 0; k < 3; ++k) lines.expect("the box bounds");
  const std::string item = h.kind == LammpsDumpKind::particles ? "ITEM: ATOMS" : "ITEM: ENTRIES";
  std::vector<std::string> words = split(lines.expect_item(item));
  h.columns.assign(words.begin() + 2, words.end());
  return h;
}

// Column positions by name.
class Columns {
 public:
  Columns(const std::vector<std::string>& names, std::string where) : names_(names), where_(std::move(where)) {}
  bool has(const std::string& name) const { return std::find(names_.begin(), names_.end(), name) != names_.end(); }
  std::size_t at(const std::string& name) const {
    auto it = std::find(names_.begin(), names_.end(), name);
    if (it == names_.end()) throw Error(where_ + ": the dump has no column " + name);
    return static_cast<std::size_t>(it - names_.begin());
  }
  std::size_t size() const { return names_.size(); }

 private:
  std::vector<std::string> names_;
  std::string where_;
};

// The numbers of one row (exactly `count` of them).
void parse_row(const std::string& text, std::size_t count, std::vector<double>& values, const DumpLines& lines) {
  values.clear();
  const char* p = text.c_str();
  while (true) {
    while (*p && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (!*p) break;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || (*end && !std::isspace(static_cast<unsigned char>(*end))))
      throw Error(lines.where() + ": unreadable number in \"" + text + "\"");
    values.push_back(v);
    p = end;
  }
  if (values.size() != count)
    throw Error(lines.where() + ": " + std::to_string(values.size()) + " values where the header names " +
                std::to_string(count) + " columns");
}

DumpLines open_frame(const LammpsDumpFrameIndex& frame, FrameHeader& header) {
  DumpLines lines(frame.path, frame.offset, frame.line);
  lines.expect_item("ITEM: TIMESTEP");
  header = read_header(lines);
  return lines;
}

// The wall-contact columns of fix wall/gran's contacts array (lammps_deck.hpp: fix ID "walls").
std::string wall_column(int k) { return "f_walls[" + std::to_string(k) + "]"; }

}  // namespace

std::vector<LammpsDumpFrameIndex> index_lammps_dump(const std::string& path) {
  std::ifstream probe(path);
  if (!probe) throw Error(path + ": cannot open the dump file");
  probe.close();
  std::vector<LammpsDumpFrameIndex> frames;
  DumpLines lines(path, 0, 1);
  std::string text;
  while (true) {
    std::int64_t offset = lines.offset();
    if (!lines.next(text)) break;
    if (text.empty()) continue;
    LammpsDumpFrameIndex f;
    if (text == "ITEM: TIME") {
      f.time = lines.expect_number("the time");
      offset = lines.offset();
      text = lines.expect("\"ITEM: TIMESTEP\"");
    }
    if (text != "ITEM: TIMESTEP") throw Error(lines.where() + ": expected \"ITEM: TIMESTEP\" (not a LAMMPS text dump?)");
    f.path = path;
    f.line = lines.line();
    f.offset = offset;
    const FrameHeader h = read_header(lines);
    f.step = h.step;
    f.kind = h.kind;
    for (std::int64_t r = 0; r < h.rows; ++r)
      lines.expect("row " + std::to_string(r + 1) + " of " + std::to_string(h.rows) + " of the frame of step " +
                   std::to_string(h.step));
    frames.push_back(f);
  }
  if (frames.empty()) throw Error(path + ": empty dump file");
  return frames;
}

namespace {

// The atoms of a particles frame: the flowing ones into the frame (sorted by id, with their
// sidewall contacts when the dump has the wall columns), the base ones by position; every atom by
// id, for the pair contacts.
struct FrameAtoms {
  struct Atom {
    int type = 0;
    std::size_t index = 0;  // into the frame (flowing) or base_position
  };
  MeasurementFrame frame;
  std::map<std::int64_t, Atom> by_id;
  std::vector<Vec3> base_position;
  std::int64_t step = 0;
};

FrameAtoms read_frame_atoms(const io::Scene& scene, const LammpsDumpFrameIndex& particles, bool walls) {
  FrameHeader header;
  DumpLines lines = open_frame(particles, header);
  const Columns col(header.columns, lines.where());
  const std::size_t c_id = col.at("id"), c_type = col.at("type"), c_x = col.at("x"), c_y = col.at("y"),
                    c_z = col.at("z"), c_vx = col.at("vx"), c_vy = col.at("vy"), c_vz = col.at("vz"),
                    c_d = col.at("diameter");
  const bool has_mass = col.has("mass");
  const std::size_t c_m = has_mass ? col.at("mass") : 0;
  std::size_t c_wall[8] = {};
  if (walls)
    for (int k = 0; k < 8; ++k) c_wall[k] = col.at(wall_column(k + 1));

  FrameAtoms out;
  out.step = header.step;
  auto& atoms = out.by_id;
  auto& base_position = out.base_position;
  struct Row {
    std::int64_t id;
    Vec3 x, v, wall_force, wall_point;
    double d, m;
    bool wall;
  };
  std::vector<Row> flowing;
  std::vector<double> v;
  for (std::int64_t r = 0; r < header.rows; ++r) {
    parse_row(lines.expect("an atom row"), col.size(), v, lines);
    const auto id = static_cast<std::int64_t>(v[c_id]);
    const int type = static_cast<int>(v[c_type]);
    const Vec3 x{v[c_x], v[c_y], v[c_z]};
    if (type == 1) {
      const double d = v[c_d];
      const double m = has_mass ? v[c_m] : kPi / 6.0 * d * d * d;  // unit particle density without a mass column
      Row row{id, x, {v[c_vx], v[c_vy], v[c_vz]}, {}, {}, d, m, false};
      if (walls && v[c_wall[0]] > 0.5) {
        row.wall = true;
        row.wall_force = {v[c_wall[1]], v[c_wall[2]], v[c_wall[3]]};
        row.wall_point = {v[c_wall[4]], v[c_wall[5]], v[c_wall[6]]};
      }
      flowing.push_back(row);
    } else if (type == 2) {
      atoms[id] = {2, base_position.size()};
      base_position.push_back(x);
    } else {
      throw Error(lines.where() + ": atom " + std::to_string(id) + " has type " + std::to_string(type) +
                  " (1: flowing, 2: base)");
    }
  }
  if (static_cast<std::int64_t>(flowing.size()) != scene.particles.count)
    throw Error(particles.path + ":" + std::to_string(particles.line) + ": the frame of step " +
                std::to_string(header.step) + " has " + std::to_string(flowing.size()) +
                " flowing (type 1) atoms, the scene " + scene.source + " has " +
                std::to_string(scene.particles.count));
  std::sort(flowing.begin(), flowing.end(), [](const Row& a, const Row& b) { return a.id < b.id; });

  MeasurementFrame& frame = out.frame;
  frame.time = particles.time ? *particles.time : static_cast<double>(header.step) * scene.run.dt;
  frame.length = scene.channel.length;
  frame.width = scene.channel.width;
  for (const Row& row : flowing) {
    atoms[row.id] = {1, frame.position.size()};
    frame.position.push_back(row.x);
    frame.velocity.push_back(row.v);
    frame.diameter.push_back(row.d);
    frame.mass.push_back(row.m);
    // A sidewall contact: the force on the particle, the branch from the contact point.
    if (row.wall)
      frame.contacts.push_back({row.wall_force,
                                {row.x.x - row.wall_point.x, row.x.y - row.wall_point.y, row.x.z - row.wall_point.z},
                                row.x,
                                false,
                                true});
  }
  return out;
}

// The pair contacts of the same step: each pair once, its force on the flowing particle, the
// branch vector to its partner's nearest periodic image.
void add_pair_contacts(FrameAtoms& atoms_of, const io::Scene& scene, const LammpsDumpFrameIndex& contacts) {

  FrameHeader ch;
  DumpLines clines = open_frame(contacts, ch);
  const auto& atoms = atoms_of.by_id;
  const auto& base_position = atoms_of.base_position;
  MeasurementFrame& frame = atoms_of.frame;
  std::vector<double> v;
  if (ch.kind != LammpsDumpKind::contacts || ch.step != atoms_of.step)
    throw Error(contacts.path + ":" + std::to_string(contacts.line) + ": not the contacts frame of step " +
                std::to_string(atoms_of.step));
  const Columns cc(ch.columns, clines.where());
  const std::size_t c_i = cc.at("c_contact_ids[1]"), c_j = cc.at("c_contact_ids[2]");
  std::size_t c_f[6];
  for (int k = 0; k < 6; ++k) c_f[k] = cc.at("c_contact_force[" + std::to_string(k + 1) + "]");
  const double L = scene.channel.length;
  std::unordered_set<std::uint64_t> seen;  // a pair listed twice (e.g. by two ranks) counts once
  for (std::int64_t r = 0; r < ch.rows; ++r) {
    parse_row(clines.expect("a contact row"), cc.size(), v, clines);
    std::int64_t i = static_cast<std::int64_t>(v[c_i]), j = static_cast<std::int64_t>(v[c_j]);
    auto ai = atoms.find(i), aj = atoms.find(j);
    if (ai == atoms.end() || aj == atoms.end())
      throw Error(clines.where() + ": contact " + std::to_string(i) + "–" + std::to_string(j) +
                  " names an atom that is not in the particles frame of step " + std::to_string(atoms_of.step));
    const std::uint64_t key = static_cast<std::uint64_t>(std::min(i, j)) << 32 | static_cast<std::uint64_t>(std::max(i, j));
    if (!seen.insert(key).second) continue;
    // Force on atom i: normal (fx fy fz) + tangential (p1 p2 p3).
    Vec3 f{v[c_f[0]] + v[c_f[3]], v[c_f[1]] + v[c_f[4]], v[c_f[2]] + v[c_f[5]]};
    FrameAtoms::Atom a = ai->second, b = aj->second;
    if (a.type == 2 && b.type == 2) continue;  // base–base pairs carry no force (excluded)
    if (a.type == 2) {                          // record a base contact from its flowing particle
      std::swap(a, b);
      f = {-f.x, -f.y, -f.z};
    }
    const Vec3& xi = frame.position[a.index];
    const Vec3& xj = b.type == 1 ? frame.position[b.index] : base_position[b.index];
    Vec3 branch{xi.x - xj.x, xi.y - xj.y, xi.z - xj.z};
    branch.x -= L * std::round(branch.x / L);  // nearest periodic image
    frame.contacts.push_back({f, branch, xi, b.type == 1});
  }
}


}  // namespace

MeasurementFrame read_lammps_frame(const io::Scene& scene, const LammpsDumpFrameIndex& particles,
                                   const LammpsDumpFrameIndex* contacts) {
  FrameAtoms atoms = read_frame_atoms(scene, particles, contacts != nullptr);
  if (contacts) add_pair_contacts(atoms, scene, *contacts);
  return std::move(atoms.frame);
}

std::map<std::int64_t, LammpsDumpStep> index_lammps_dump_steps(const std::vector<std::string>& paths) {
  std::map<std::int64_t, LammpsDumpStep> steps;
  for (const std::string& path : paths)
    for (const LammpsDumpFrameIndex& f : index_lammps_dump(path)) {
      auto& slot = f.kind == LammpsDumpKind::particles ? steps[f.step].particles : steps[f.step].contacts;
      if (slot)
        throw Error(f.path + ":" + std::to_string(f.line) + ": a second " +
                    (f.kind == LammpsDumpKind::particles ? "particles" : "contacts") + " frame of step " +
                    std::to_string(f.step) + " (the first is in " + slot->path + ")");
      slot = f;
    }
  return steps;
}

MeasurementFrame read_lammps_step(const io::Scene& scene, std::int64_t step, const LammpsDumpStep& frames, bool contacts) {
  if (!frames.particles) {
    const LammpsDumpFrameIndex& c = *frames.contacts;
    throw Error(c.path + ":" + std::to_string(c.line) + ": contacts of step " + std::to_string(step) +
                " without a particles dump of that step");
  }
  if (contacts && !frames.contacts)
    throw Error(frames.particles->path + ":" + std::to_string(frames.particles->line) + ": no contacts dump of step " +
                std::to_string(step) + " (the scene's stress fields need one per particles frame)");
  return read_lammps_frame(scene, *frames.particles, contacts ? &*frames.contacts : nullptr);
}

}  // namespace granflow::dem
