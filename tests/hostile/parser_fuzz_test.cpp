// Fuzz of the scene parser and the profiles reader with a fixed seed: random bytes, random
// truncations and random key/value mutations of a valid file (for HDF5: files written with parts
// dropped or replaced; flipping bytes inside an HDF5 file tests the HDF5 library, which can loop
// on a damaged B-tree, not the reader). Every case must end as a valid
// result or as one granflow::Error of one line — no crash, no hang, no other exception. Values
// of a valid profiles file replaced by ones outside their ranges are refused naming the dataset
// and the bin.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <random>

#include "../cli/synthetic_profiles.hpp"
#include "../io/test_files.hpp"
#include "granflow/io/error.hpp"
#include "granflow/io/profile_ranges.hpp"
#include "granflow/io/profiles_file.hpp"
#include "granflow/io/scene.hpp"
#include "granflow/io/standard_groups.hpp"

namespace granflow::testing {
namespace {

constexpr int kCasesPerKind = 150;

// Runs f; a granflow::Error must be one line. Returns whether f succeeded.
bool one_line_or_valid(const std::function<void()>& f, const std::string& what) {
  try {
    f();
    return true;
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_FALSE(message.empty()) << what;
    EXPECT_EQ(message.find('\n'), std::string::npos) << what << ": " << message;
  }
  return false;
}

std::string random_bytes(std::mt19937_64& rng, std::size_t max_size) {
  std::uniform_int_distribution<std::size_t> size(0, max_size);
  std::uniform_int_distribution<int> byte(0, 255);
  std::string s(size(rng), '\0');
  for (char& c : s) c = static_cast<char>(byte(rng));
  return s;
}

// Every key of the format with its value, from the default scene.
std::string full_scene() { return io::scene_to_toml(io::parse_scene("[measure]\nfields = [\"vx\", \"phi\"]\n")); }

// Replaces one value (or key) of a TOML text with a hostile one.
std::string mutate_scene(const std::string& toml, std::mt19937_64& rng) {
  static const std::vector<std::string> values = {
      "0",   "-0.0",       "1e308", "-1e308", "nan",    "inf",    "-inf",         "1e-300",     "9223372036854775807",
      "-1",  "0.1000001",  "true",  "\"x\"",  "[1, 2]", "{a = 1}", "1979-05-27", "\"\"", "[]", "0x10", "1_000"};
  std::vector<std::size_t> lines = {0};
  for (std::size_t k = 0; k < toml.size(); ++k)
    if (toml[k] == '\n') lines.push_back(k + 1);
  std::string out = toml;
  const std::size_t start = lines[std::uniform_int_distribution<std::size_t>(0, lines.size() - 1)(rng)];
  const std::size_t end = out.find('\n', start);
  const std::size_t equals = out.find(" = ", start);
  if (equals == std::string::npos || equals > end) return out.insert(start, "garbage = 1\n");
  if (std::uniform_int_distribution<int>(0, 4)(rng) == 0) return out.replace(start, equals - start, "unknown_key");
  return out.replace(equals + 3, end - equals - 3, values[std::uniform_int_distribution<std::size_t>(0, values.size() - 1)(rng)]);
}

TEST(SceneFuzz, RandomBytesTruncationsAndMutationsEndCleanly) {
  std::mt19937_64 rng(20240601);
  const std::string valid = full_scene();
  int parsed = 0;
  for (int k = 0; k < kCasesPerKind; ++k) {
    const std::string bytes = random_bytes(rng, 300);
    parsed += one_line_or_valid([&] { io::parse_scene(bytes, "fuzz.toml"); }, "random bytes");
    const std::string cut = valid.substr(0, std::uniform_int_distribution<std::size_t>(0, valid.size())(rng));
    parsed += one_line_or_valid([&] { io::parse_scene(cut, "fuzz.toml"); }, "truncation: " + cut);
    std::string mutated = valid;
    for (int m = 0, n = std::uniform_int_distribution<int>(1, 3)(rng); m < n; ++m) mutated = mutate_scene(mutated, rng);
    parsed += one_line_or_valid(
        [&] {
          // A mutation that parses is a valid scene: it must write and read back the same.
          const io::Scene s = io::parse_scene(mutated, "fuzz.toml");
          EXPECT_EQ(io::scene_values(io::parse_scene(io::scene_to_toml(s))), io::scene_values(s)) << mutated;
        },
        "mutation: " + mutated);
  }
  EXPECT_GT(parsed, kCasesPerKind / 10);  // the truncations at line ends and harmless mutations parse
}

// A profiles file whose parts are kept, dropped or replaced at random: maps of any shape, grids
// of any length with NaN and infinite values, missing groups, a scene of hostile values.
void write_mutated_profiles(const std::string& path, std::mt19937_64& rng) {
  auto chance = [&](int percent) { return std::uniform_int_distribution<int>(0, 99)(rng) < percent; };
  auto size = [&] { return std::uniform_int_distribution<Eigen::Index>(0, 6)(rng); };
  auto value = [&] {
    static const double special[] = {0.0, -1.0, 1e308, -1e308, NAN, INFINITY, 0.5, 1e-300};
    return chance(30) ? special[std::uniform_int_distribution<int>(0, 7)(rng)]
                      : std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
  };
  auto vector = [&](Eigen::Index n) {
    Eigen::VectorXd v(n);
    for (Eigen::Index k = 0; k < n; ++k) v[k] = value();
    return v;
  };
  auto map = [&](Eigen::Index rows, Eigen::Index cols) {
    io::SectionMap m(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index k = 0; k < cols; ++k) m(i, k) = value();
    return m;
  };
  const Eigen::Index ny = size(), nz = size();
  io::Hdf5Writer out(path, chance(90) ? "profiles" : "field", chance(90) ? io::kProfilesFormatVersion : 99);
  if (chance(90)) {
    io::Scene scene;
    scene.particles.count = std::uniform_int_distribution<std::int64_t>(-5, 100)(rng);
    scene.channel.width = value();
    scene.run.dt = value();
    io::write_scene_group(out, scene);
  }
  if (chance(90)) out.write("/grid/y", vector(chance(80) ? ny : size()));
  if (chance(90)) out.write("/grid/z", vector(chance(80) ? nz : size()));
  for (const char* name : {"vx", "phi", "q6"}) {
    if (chance(80)) out.write(std::string("/mean/") + name, chance(80) ? map(ny, nz) : map(size(), size()));
    if (chance(80)) out.write(std::string("/std/") + name, chance(80) ? map(ny, nz) : map(size(), size()));
  }
  if (chance(90)) out.write("/fine/y", vector(size()));
  if (chance(90)) out.write("/fine/number_density", map(size(), nz));
  if (chance(50)) out.attribute("/measurement", "q6_cutoff", value());
  if (chance(90)) io::write_provenance_group(out, io::Provenance{});
  out.close();
}

TEST(ProfilesFuzz, RandomBytesTruncationsAndMutationsEndCleanly) {
  ScratchFolder dir;
  const std::string valid_path = dir.file("valid.h5");
  io::write_profiles(valid_path, synthetic_profiles(8.0, 6.0));
  std::ifstream in(valid_path, std::ios::binary);
  const std::string valid((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GT(valid.size(), 1000u);
  std::mt19937_64 rng(7);
  const std::string path = dir.file("fuzz.h5");
  auto read = [&](const std::string& what) { return one_line_or_valid([&] { io::read_profiles(path); }, what); };
  auto read_bytes = [&](const std::string& bytes, const std::string& what) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return read(what);
  };
  int refused = 0;
  for (int k = 0; k < kCasesPerKind; ++k) {
    EXPECT_FALSE(read_bytes(random_bytes(rng, 2000), "random bytes"));
    EXPECT_FALSE(read_bytes(valid.substr(0, std::uniform_int_distribution<std::size_t>(0, valid.size() - 1)(rng)),
                            "truncation"));
    write_mutated_profiles(path, rng);
    refused += !read("mutation " + std::to_string(k));
  }
  EXPECT_GT(refused, kCasesPerKind / 2);  // most mutations break a rule the reader checks
  EXPECT_TRUE(read_bytes(valid, "the valid file"));
}

// The message of reading path, or "" when it reads.
std::string read_error(const std::string& path) {
  try {
    io::read_profiles(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ProfilesFuzz, ValuesOutsideTheirRangesAreNamedByFileDatasetAndBin) {
  ScratchFolder dir;
  const std::string path = dir.file("p.h5");
  const io::Profiles valid = synthetic_profiles(8.0, 6.0);
  auto with = [&](const std::string& group, const std::string& name, Eigen::Index i, Eigen::Index k, double v) {
    io::Profiles p = valid;
    (group == "mean" ? p.mean : p.std)[name](i, k) = v;
    io::write_profiles(path, p);
    return read_error(path);
  };
  // Bin [2][1] is at y = 2.5, z = -1.5, inside the material (φ ≈ 0.55).
  ASSERT_GE(valid.mean.at("phi")(2, 1), io::kMaterialVolumeFraction);
  EXPECT_EQ(with("mean", "phi", 2, 1, 1.2), path + ": /mean/phi[2][1] (y = 2.5, z = -1.5) is 1.2, outside [0, 1]");
  EXPECT_EQ(with("mean", "phi", 2, 1, NAN), path + ": /mean/phi[2][1] (y = 2.5, z = -1.5) is nan, not measured; every bin must have it");
  EXPECT_EQ(with("mean", "q6", 2, 1, 1.5), path + ": /mean/q6[2][1] (y = 2.5, z = -1.5) is 1.5, outside [0, 1]");
  EXPECT_EQ(with("mean", "pressure", 2, 1, -1.0),
            path + ": /mean/pressure[2][1] (y = 2.5, z = -1.5) is -1, outside at least 0 inside the material");
  EXPECT_EQ(with("mean", "vx", 2, 1, NAN),
            path + ": /mean/vx[2][1] (y = 2.5, z = -1.5) is nan, not measured inside the material (phi >= 0.3)");
  EXPECT_EQ(with("std", "vx", 2, 1, -0.1), path + ": /std/vx[2][1] (y = 2.5, z = -1.5) is -0.1, outside at least 0");
  EXPECT_EQ(with("mean", "mu", 2, 1, INFINITY), path + ": /mean/mu[2][1] (y = 2.5, z = -1.5) is inf, not a finite value");
  EXPECT_EQ(with("mean", "q6", 2, 1, NAN), "");  // no in-layer neighbours: not measured, allowed
  // a bounded order parameter a few ulps above 1 is round-off and reads; 1e-9 above is refused
  EXPECT_EQ(with("mean", "q6", 2, 1, 1.0000000000000009), "");
  EXPECT_EQ(with("mean", "q6", 2, 1, 1.000000001), path + ": /mean/q6[2][1] (y = 2.5, z = -1.5) is 1.000000001, outside [0, 1]");
  {
    io::Profiles p = valid;
    p.y[3] = p.y[2];
    io::write_profiles(path, p);
    EXPECT_EQ(read_error(path), path + ": /grid/y[3] is 2.5, not above the previous bin centre 2.5");
  }

  // Random bins of random maps set to hostile values: each case reads, or is refused with one
  // line naming the file, the dataset and the bin that was changed.
  std::mt19937_64 rng(11);
  const double hostile[] = {NAN, INFINITY, -INFINITY, -1.0, -1e-9, 1.0000001, 2.0, 1e300, -1e300, 0.0, 0.5};
  std::vector<std::pair<std::string, std::string>> maps;
  for (const auto& [name, m] : valid.mean) maps.emplace_back("mean", name);
  for (const auto& [name, m] : valid.std) maps.emplace_back("std", name);
  int refused = 0;
  for (int c = 0; c < kCasesPerKind; ++c) {
    const auto& [group, name] = maps[std::uniform_int_distribution<std::size_t>(0, maps.size() - 1)(rng)];
    const Eigen::Index i = std::uniform_int_distribution<Eigen::Index>(0, Eigen::Index(valid.ny()) - 1)(rng);
    const Eigen::Index k = std::uniform_int_distribution<Eigen::Index>(0, Eigen::Index(valid.nz()) - 1)(rng);
    const double v = hostile[std::uniform_int_distribution<int>(0, std::size(hostile) - 1)(rng)];
    const std::string message = with(group, name, i, k, v);
    if (message.empty()) continue;
    ++refused;
    EXPECT_THAT(message, ::testing::StartsWith(path + ": /" + group + "/" + name + "[" + std::to_string(i) + "][" +
                                               std::to_string(k) + "] (y = "));
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_GT(refused, kCasesPerKind / 3);  // infinities always, and most of the rest
}

}  // namespace
}  // namespace granflow::testing
