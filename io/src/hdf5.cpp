#include "crushband/io/hdf5.hpp"

#include <hdf5.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "crushband/io/errors.hpp"

namespace crushband::io {

namespace {
// A write the library refused (full disk, permissions) or a file that is not what it should be.
[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  // The library keeps the system's reason (a full disk) in errno.
  throw WriteError(file.string() + ": HDF5: " + what + (errno ? std::string(": ") + std::strerror(errno) : ""));
}
[[noreturn]] void fail_reading(const std::filesystem::path& file, const std::string& what) {
  throw FormatError(file.string() + ": HDF5: " + what);
}

// Every dataset carries a Fletcher32 checksum over its data, verified by every read; the 1.8
// file format and later checksums the metadata too, so no flipped byte is read back as a value.
hid_t checksummed_dataset(const std::vector<hsize_t>& dims) {
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  bool empty = dims.empty();
  for (const hsize_t d : dims) empty = empty || d == 0;
  if (!empty) {  // filters need chunks; one chunk holds the whole array
    H5Pset_chunk(plist, int(dims.size()), dims.data());
    H5Pset_fletcher32(plist);
  }
  return plist;
}
}  // namespace

Hdf5File::Hdf5File(const std::filesystem::path& file, Mode mode) : file_(file) {
  // A file whose close failed (a full disk) stays on the library's list, and its clean-up at exit
  // then crashes; without it the process ends with the error it reported.
  static const bool no_exit_cleanup = H5dont_atexit() >= 0;
  (void)no_exit_cleanup;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions below
  if (mode == Mode::create) {
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
    // Creation order tracked so snapshots list in the order they were written.
    const hid_t plist = H5Pcreate(H5P_FILE_CREATE);
    H5Pset_link_creation_order(plist, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(access, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    id_ = H5Fcreate(file.string().c_str(), H5F_ACC_TRUNC, plist, access);
    H5Pclose(access);
    H5Pclose(plist);
    if (id_ < 0) fail(file, "cannot create");
  } else {
    id_ = H5Fopen(file.string().c_str(), mode == Mode::read ? H5F_ACC_RDONLY : H5F_ACC_RDWR, H5P_DEFAULT);
    if (id_ < 0) fail_reading(file, "cannot open: missing, not an HDF5 file, or damaged");
  }
}

Hdf5File::~Hdf5File() {
  if (id_ >= 0) H5Fclose(hid_t(id_));
}

void Hdf5File::close() {
  const herr_t status = H5Fclose(hid_t(id_));
  id_ = -1;
  if (status < 0) fail(file_, "cannot write (close)");
}

void Hdf5File::ensure_groups(const std::string& path) {
  for (std::size_t slash = path.find('/', 1); slash != std::string::npos; slash = path.find('/', slash + 1)) {
    const std::string group = path.substr(0, slash);
    if (H5Lexists(hid_t(id_), group.c_str(), H5P_DEFAULT) > 0) continue;
    const hid_t plist = H5Pcreate(H5P_GROUP_CREATE);
    H5Pset_link_creation_order(plist, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    const hid_t g = H5Gcreate2(hid_t(id_), group.c_str(), H5P_DEFAULT, plist, H5P_DEFAULT);
    H5Pclose(plist);
    if (g < 0) fail(file_, "cannot create group " + group);
    H5Gclose(g);
  }
}

void Hdf5File::write(const std::string& path, std::span<const double> data, const std::vector<std::size_t>& shape) {
  write_array(path, H5T_NATIVE_DOUBLE, data.data(), shape);
}

void Hdf5File::write(const std::string& path, std::span<const std::int64_t> data,
                     const std::vector<std::size_t>& shape) {
  write_array(path, H5T_NATIVE_INT64, data.data(), shape);
}

void Hdf5File::write_array(const std::string& path, std::int64_t type, const void* data,
                           const std::vector<std::size_t>& shape) {
  ensure_groups(path);
  if (exists(path)) remove(path);
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t plist = checksummed_dataset(dims);
  const hid_t set = H5Dcreate2(hid_t(id_), path.c_str(), hid_t(type), space, H5P_DEFAULT, plist, H5P_DEFAULT);
  const herr_t status = set < 0 ? -1 : H5Dwrite(set, hid_t(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (set >= 0) H5Dclose(set);
  H5Pclose(plist);
  H5Sclose(space);
  if (status < 0) fail(file_, "cannot write " + path);
}

std::vector<double> Hdf5File::read(const std::string& path) const {
  const hid_t set = H5Dopen2(hid_t(id_), path.c_str(), H5P_DEFAULT);
  if (set < 0) fail_reading(file_, "no dataset " + path);
  const hid_t space = H5Dget_space(set);
  std::vector<double> out(std::size_t(H5Sget_simple_extent_npoints(space)));
  const herr_t status = H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(set);
  if (status < 0) fail_reading(file_, "cannot read " + path + " (its checksum does not match: the file is damaged)");
  return out;
}

bool Hdf5File::exists(const std::string& path) const {
  for (std::size_t slash = path.find('/', 1); slash != std::string::npos; slash = path.find('/', slash + 1))
    if (H5Lexists(hid_t(id_), path.substr(0, slash).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(hid_t(id_), path.c_str(), H5P_DEFAULT) > 0;
}

void Hdf5File::write_attribute(const std::string& object, const std::string& name, const std::string& value) {
  if (object != "/") ensure_groups(object + "/");
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::max<std::size_t>(1, value.size()));
  const hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists_by_name(hid_t(id_), object.c_str(), name.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(hid_t(id_), object.c_str(), name.c_str(), H5P_DEFAULT);
  const hid_t attribute =
      H5Acreate_by_name(hid_t(id_), object.c_str(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t status = attribute < 0 ? -1 : H5Awrite(attribute, type, value.data());
  if (attribute >= 0) H5Aclose(attribute);
  H5Sclose(space);
  H5Tclose(type);
  if (status < 0) fail(file_, "cannot write attribute " + object + ":" + name);
}

std::string Hdf5File::read_attribute(const std::string& object, const std::string& name) const {
  const hid_t attribute = H5Aopen_by_name(hid_t(id_), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attribute < 0) fail_reading(file_, "no attribute " + object + ":" + name);
  const hid_t type = H5Aget_type(attribute);
  std::string value(H5Tget_size(type), '\0');
  const herr_t status = H5Aread(attribute, type, value.data());
  H5Tclose(type);
  H5Aclose(attribute);
  if (status < 0) fail_reading(file_, "cannot read attribute " + object + ":" + name);
  return value;
}

std::vector<std::string> Hdf5File::children(const std::string& group) const {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  hsize_t index = 0;
  if (H5Literate_by_name(hid_t(id_), group.c_str(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &index, collect, &names,
                          H5P_DEFAULT) < 0)
    fail_reading(file_, "cannot list " + group);
  return names;
}

void Hdf5File::remove(const std::string& path) {
  if (H5Ldelete(hid_t(id_), path.c_str(), H5P_DEFAULT) < 0) fail(file_, "cannot remove " + path);
}

void Hdf5File::flush() {
  if (H5Fflush(hid_t(id_), H5F_SCOPE_GLOBAL) < 0) fail(file_, "cannot write (flush)");
}

}  // namespace crushband::io
