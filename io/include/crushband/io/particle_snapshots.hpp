#pragma once
// Particle snapshots: one HDF5 group per output (/snapshots/step_<n>) and an XDMF file beside it
// that ParaView opens as a time series. Both are complete after every write, so an interrupted
// run keeps what it wrote.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "crushband/io/hdf5.hpp"

namespace crushband::io {

enum class FieldType { scalar, vector, tensor6 };  // 1, 3 and 6 values per particle

struct ParticleField {
  std::string name;
  FieldType type = FieldType::scalar;
  std::span<const double> values;  // particle-major: values[p·size + c]
};

class ParticleSnapshots {
 public:
  // A new file stores the scene text and the program version; `resume_after_step` reopens an
  // existing one and drops the snapshots written after that step.
  ParticleSnapshots(const std::filesystem::path& h5, const std::string& scene_text, const std::string& version);
  ParticleSnapshots(const std::filesystem::path& h5, long resume_after_step);

  // positions: 2 values per particle (x, y).
  void write(long step, double time, std::span<const double> positions, std::span<const ParticleField> fields);

 private:
  struct Entry {
    long step;
    double time;
    std::size_t particles;
    std::vector<std::pair<std::string, FieldType>> fields;
  };
  void write_xdmf() const;
  Hdf5File file_;
  std::filesystem::path xdmf_;
  std::vector<Entry> entries_;
};

// Component order of a symmetric tensor in XDMF's Tensor6: xx, xy, xz, yy, yz, zz.
constexpr int tensor6_row[6] = {0, 0, 0, 1, 1, 2};
constexpr int tensor6_col[6] = {0, 1, 2, 1, 2, 2};

}  // namespace crushband::io
