#pragma once
// HDF5 files of double arrays and string attributes, through the one HDF5 of the program (the
// OpenMPI build that deal.II links). Used for particle snapshots and checkpoints (doubles; 64-bit
// integers for the XDMF topology). Every dataset is checksummed and verified on read: a damaged
// file is a FormatError, a refused write a WriteError (crushband/io/errors.hpp).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace crushband::io {

class Hdf5File {
 public:
  enum class Mode { create, append, read };
  Hdf5File(const std::filesystem::path& file, Mode mode);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  // Row-major array of the given shape at `path` ("/group/name"); missing groups are created.
  void write(const std::string& path, std::span<const double> data, const std::vector<std::size_t>& shape);
  void write(const std::string& path, std::span<const std::int64_t> data, const std::vector<std::size_t>& shape);
  std::vector<double> read(const std::string& path) const;
  bool exists(const std::string& path) const;
  // String attribute on an object (a group or dataset path, "/" for the file).
  void write_attribute(const std::string& object, const std::string& name, const std::string& value);
  std::string read_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::string> children(const std::string& group) const;  // names, in creation order
  void remove(const std::string& path);
  void flush();
  // Closes the file, throwing if what it buffered could not be written (the destructor cannot).
  void close();
  const std::filesystem::path& file() const { return file_; }

 private:
  void ensure_groups(const std::string& path);
  void write_array(const std::string& path, std::int64_t type, const void* data, const std::vector<std::size_t>& shape);
  std::int64_t id_ = -1;
  std::filesystem::path file_;
};

}  // namespace crushband::io
