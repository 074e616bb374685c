#pragma once
// A thin layer over the HDF5 C++ API for granflow's files: typed datasets and attributes with
// paths, a format marker and version on the root group, and every HDF5 failure turned into one
// granflow::Error line naming the file and the object.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace granflow::io {

// A cross-section map: rows are y bins, columns z bins, stored [ny][nz] as in the files.
using SectionMap = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class Hdf5Writer {
 public:
  // Creates (truncates) path and stamps the root with granflow_format = format, format_version.
  Hdf5Writer(const std::string& path, const std::string& format, int version);
  ~Hdf5Writer();
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  // Datasets; parent groups are created as needed; large ones are compressed.
  void write(const std::string& name, const SectionMap& values);
  void write(const std::string& name, const Eigen::VectorXd& values);
  void write(const std::string& name, const std::vector<double>& values, std::size_t columns = 1);
  void write(const std::string& name, const std::vector<std::int64_t>& values, std::size_t columns = 1);
  // Attributes on a group or dataset (created as a group if absent).
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name, std::int64_t value);
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void close();  // flushes; throws if the write failed

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class Hdf5Reader {
 public:
  // Opens path and checks the format marker and version; throws a one-line Error otherwise.
  Hdf5Reader(const std::string& path, const std::string& format, int version);
  ~Hdf5Reader();
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

  bool has(const std::string& name) const;
  std::vector<std::string> members(const std::string& group) const;  // names in a group
  std::vector<std::size_t> shape(const std::string& name) const;
  SectionMap read_map(const std::string& name) const;
  Eigen::VectorXd read_vector(const std::string& name) const;
  std::vector<double> read_doubles(const std::string& name) const;
  std::vector<std::int64_t> read_integers(const std::string& name) const;

  std::vector<std::string> attribute_names(const std::string& object) const;
  bool has_attribute(const std::string& object, const std::string& name) const;
  double read_number(const std::string& object, const std::string& name) const;
  std::int64_t read_integer(const std::string& object, const std::string& name) const;
  std::string read_string(const std::string& object, const std::string& name) const;
  bool is_string_attribute(const std::string& object, const std::string& name) const;

  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granflow::io
