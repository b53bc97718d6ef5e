#include "core/hdf5_file.h"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "core/error.h"
#include "core/files.h"

namespace geohazard::core {

namespace {

template <typename T>
hid_t native_type();
template <>
hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t native_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <>
hid_t native_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <>
hid_t native_type<std::int64_t>() { return H5T_NATIVE_INT64; }

template <typename T>
void write_dataset(hid_t file, const std::string& name, const std::vector<T>& data,
                   const std::string& path) {
  const hsize_t dims[1] = {data.size()};
  const hid_t space = H5Screate_simple(1, dims, nullptr);
  // Names with '/' ("cells/vertices") create their groups.
  const hid_t links = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(links, 1);
  // Every chunk carries HDF5's Fletcher-32 checksum, which each read verifies: a damaged file
  // (a checkpoint cut short or corrupted on disk) is an error, never silently wrong data.
  const hid_t create = H5Pcreate(H5P_DATASET_CREATE);
  if (!data.empty()) {
    const hsize_t chunk[1] = {std::min<hsize_t>(data.size(), hsize_t(1) << 18)};
    H5Pset_chunk(create, 1, chunk);
    H5Pset_fletcher32(create);
  }
  const hid_t set =
      H5Dcreate2(file, name.c_str(), native_type<T>(), space, links, create, H5P_DEFAULT);
  H5Pclose(create);
  H5Pclose(links);
  herr_t status = -1;
  if (set >= 0)
    status = H5Dwrite(set, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  if (set >= 0) H5Dclose(set);
  H5Sclose(space);
  if (status < 0) throw std::runtime_error("HDF5: cannot write dataset " + name + " in " + path);
}

template <typename T>
std::vector<T> read_dataset(hid_t file, const std::string& name, const std::string& path) {
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (set < 0) throw InputError(path, name, "dataset missing from the HDF5 file");
  const hid_t space = H5Dget_space(set);
  hsize_t dims[1] = {0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  std::vector<T> data(dims[0]);
  const herr_t status =
      H5Dread(set, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  // Only a failed read asks whether the dataset carries a checksum, for the message.
  bool checksummed = false;
  if (status < 0) {
    const hid_t create = H5Dget_create_plist(set);
    unsigned flags = 0, config = 0;
    std::size_t n_values = 0;
    checksummed = H5Pget_filter_by_id2(create, H5Z_FILTER_FLETCHER32, &flags, &n_values, nullptr, 0,
                                       nullptr, &config) >= 0;
    H5Pclose(create);
  }
  H5Sclose(space);
  H5Dclose(set);
  if (status < 0)
    throw InputError(path, name,
                     checksummed ? "cannot read dataset: its checksum does not match its data "
                                   "(the file is damaged)"
                                 : "cannot read dataset (the file is damaged)");
  return data;
}

template <typename T>
void write_attribute(hid_t file, const std::string& name, T value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr =
      H5Acreate2(file, name.c_str(), native_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, native_type<T>(), &value);
  H5Aclose(attr);
  H5Sclose(space);
}

template <typename T>
T read_attribute(hid_t file, const std::string& name, const std::string& path) {
  if (H5Aexists(file, name.c_str()) <= 0) throw InputError(path, name, "attribute missing");
  const hid_t attr = H5Aopen(file, name.c_str(), H5P_DEFAULT);
  T value{};
  H5Aread(attr, native_type<T>(), &value);
  H5Aclose(attr);
  return value;
}

}  // namespace

Hdf5Writer::Hdf5Writer(const std::string& path) : path_(path) {
  file_ = H5Fcreate(temporary_name(path).c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw std::runtime_error("HDF5: cannot create " + temporary_name(path));
}

Hdf5Writer::~Hdf5Writer() {
  // Not closed: a failed write. It never replaces a good file, and its temporary goes.
  if (file_ < 0) return;
  H5Fclose(file_);
  std::remove(temporary_name(path_).c_str());
}

void Hdf5Writer::write(const std::string& name, const std::vector<double>& data) {
  write_dataset(file_, name, data, path_);
}
void Hdf5Writer::write(const std::string& name, const std::vector<std::int32_t>& data) {
  write_dataset(file_, name, data, path_);
}
void Hdf5Writer::write(const std::string& name, const std::vector<std::uint8_t>& data) {
  write_dataset(file_, name, data, path_);
}
void Hdf5Writer::attribute(const std::string& name, double value) {
  write_attribute(file_, name, value);
}
void Hdf5Writer::attribute(const std::string& name, std::int64_t value) {
  write_attribute(file_, name, value);
}
void Hdf5Writer::attribute(const std::string& name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file_, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, value.c_str());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

void Hdf5Writer::close() {
  if (file_ < 0) return;
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
  H5Fclose(file_);
  file_ = -1;
  commit_file(temporary_name(path_), path_);
}

Hdf5Reader::Hdf5Reader(const std::string& path) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path, "", "not a readable HDF5 file");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw InputError(path, "", "cannot open the HDF5 file");
}

Hdf5Reader::~Hdf5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool Hdf5Reader::has(const std::string& name) const {
  // H5Lexists needs every group on the way to exist.
  for (std::size_t slash = name.find('/'); slash != std::string::npos;
       slash = name.find('/', slash + 1))
    if (H5Lexists(file_, name.substr(0, slash).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0;
}
bool Hdf5Reader::has_attribute(const std::string& name) const {
  return H5Aexists(file_, name.c_str()) > 0;
}
std::vector<double> Hdf5Reader::read_real(const std::string& name) const {
  return read_dataset<double>(file_, name, path_);
}
std::vector<std::int32_t> Hdf5Reader::read_int(const std::string& name) const {
  return read_dataset<std::int32_t>(file_, name, path_);
}
std::vector<std::uint8_t> Hdf5Reader::read_byte(const std::string& name) const {
  return read_dataset<std::uint8_t>(file_, name, path_);
}
double Hdf5Reader::real_attribute(const std::string& name) const {
  return read_attribute<double>(file_, name, path_);
}
std::int64_t Hdf5Reader::int_attribute(const std::string& name) const {
  return read_attribute<std::int64_t>(file_, name, path_);
}
std::string Hdf5Reader::text_attribute(const std::string& name) const {
  if (H5Aexists(file_, name.c_str()) <= 0) throw InputError(path_, name, "attribute missing");
  const hid_t attr = H5Aopen(file_, name.c_str(), H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  std::string value(H5Tget_size(type), '\0');
  H5Aread(attr, type, value.data());
  H5Tclose(type);
  H5Aclose(attr);
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

}  // namespace geohazard::core
