#pragma once
/// Minimal HDF5 access for stage hand-off and checkpoints: named 1D datasets of doubles, 32-bit
/// and 64-bit integers, and scalar attributes on the root group. A file being written lives
/// under a temporary name until close() renames it.

#include <cstdint>
#include <string>
#include <vector>

namespace geohazard::core {

class Hdf5Writer {
 public:
  /// Opens path.tmp for writing; close() renames it to path.
  explicit Hdf5Writer(const std::string& path);
  ~Hdf5Writer();
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  void write(const std::string& name, const std::vector<double>& data);
  void write(const std::string& name, const std::vector<std::int32_t>& data);
  void write(const std::string& name, const std::vector<std::uint8_t>& data);
  void attribute(const std::string& name, double value);
  void attribute(const std::string& name, std::int64_t value);
  void attribute(const std::string& name, const std::string& value);
  void close();

 private:
  std::string path_;
  long file_ = -1;
};

class Hdf5Reader {
 public:
  /// Opens an existing file; throws InputError naming it when it cannot be read.
  explicit Hdf5Reader(const std::string& path);
  ~Hdf5Reader();
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

  bool has(const std::string& name) const;
  bool has_attribute(const std::string& name) const;
  std::vector<double> read_real(const std::string& name) const;
  std::vector<std::int32_t> read_int(const std::string& name) const;
  std::vector<std::uint8_t> read_byte(const std::string& name) const;
  double real_attribute(const std::string& name) const;
  std::int64_t int_attribute(const std::string& name) const;
  std::string text_attribute(const std::string& name) const;

 private:
  std::string path_;
  long file_ = -1;
};

}  // namespace geohazard::core
