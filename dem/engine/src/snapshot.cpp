#include "granflow/dem/snapshot.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "granflow/io/atomic_file.hpp"
#include "granflow/io/error.hpp"

namespace granflow::dem {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPrefix = "snapshot.";
constexpr const char* kSuffix = ".dump";

// Whether a file name is that of a frame: snapshot.DIGITS.dump.
bool is_snapshot_name(const std::string& name) {
  const std::string prefix = kPrefix, suffix = kSuffix;
  if (name.size() <= prefix.size() + suffix.size() || !name.starts_with(prefix) || !name.ends_with(suffix)) return false;
  std::int64_t step = 0;
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + name.size() - suffix.size();
  const auto [end, status] = std::from_chars(first, last, step);
  return status == std::errc() && end == last;
}

void write_frame(std::FILE* f, const Simulation& sim) {
  const ParticleState& s = sim.particles();
  const BumpyBase& b = sim.base();
  const double Lx = sim.model().length, half_width = 0.5 * sim.model().width;
  double y_lo = -b.radius, y_hi = 1.0;
  for (double y : b.y) y_lo = std::min(y_lo, y - b.radius);
  for (std::size_t i = 0; i < s.size(); ++i) y_hi = std::max(y_hi, s.y[i] + s.radius[i]);
  std::fprintf(f, "ITEM: TIME\n%.17g\nITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\n", sim.time(),
               static_cast<long long>(sim.step_count()), s.size() + b.size());
  std::fprintf(f, "ITEM: BOX BOUNDS pp ff ff\n0 %.10g\n%.10g %.10g\n%.10g %.10g\n", Lx, y_lo, y_hi, -half_width,
               half_width);
  std::fprintf(f, "ITEM: ATOMS id type x y z radius diameter mass vx vy vz omegax omegay omegaz\n");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double x = s.x[i] - Lx * std::floor(s.x[i] / Lx);
    std::fprintf(f, "%lld 1 %.9g %.9g %.9g %.6g %.6g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n",
                 static_cast<long long>(s.id[i] + 1), x, s.y[i], s.z[i], s.radius[i], 2.0 * s.radius[i], s.mass[i], s.vx[i],
                 s.vy[i], s.vz[i], s.wx[i], s.wy[i], s.wz[i]);
  }
  for (std::size_t k = 0; k < b.size(); ++k)
    std::fprintf(f, "%lld 2 %.9g %.9g %.9g %.6g %.6g 0 0 0 0 0 0 0\n", static_cast<long long>(s.size() + k + 1), b.x[k],
                 b.y[k], b.z[k], b.radius, 2.0 * b.radius);
}

}  // namespace

std::string snapshot_path(const std::string& folder, std::int64_t step) {
  return (fs::path(folder) / (kPrefix + std::to_string(step) + kSuffix)).string();
}

void write_snapshot(const std::string& folder, const Simulation& sim) {
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) throw Error(folder + ": cannot create the snapshot folder (" + error.message() + ")");
  const std::string path = snapshot_path(folder, sim.step_count());
  io::write_atomically(path, [&](const std::string& temporary) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(temporary.c_str(), "w"), &std::fclose);
    if (!file) throw Error(path + ": cannot write the snapshot");
    write_frame(file.get(), sim);
    // The whole frame is handed to the file system, its errors seen, before the rename shows it.
    if (std::fflush(file.get()) != 0 || std::ferror(file.get())) throw Error(path + ": cannot write the snapshot");
  });
}

void remove_snapshots(const std::string& folder) {
  std::error_code error;
  fs::directory_iterator entries(folder, error);
  if (error) return;  // no folder: no frames
  for (const fs::directory_entry& entry : entries)
    if (is_snapshot_name(entry.path().filename().string())) fs::remove(entry.path(), error);
}

}  // namespace granflow::dem
