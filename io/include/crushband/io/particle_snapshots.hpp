#pragma once
// Particle snapshots: one HDF5 group per output (/snapshots/step_<n>) and an XDMF file beside it
// that ParaView (its default reader) and meshio open as a time series. Both are complete after
// every write, so an interrupted run keeps what it wrote. The layout is in docs/outputs.md.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "crushband/io/hdf5.hpp"

namespace crushband::io {

// 1, 3 and 9 values per particle; a tensor row-major (xx, xy, xz, yx, yy, yz, zx, zy, zz), XDMF's
// "Tensor", which every reader labels alike (readers disagree on the order of "Tensor6").
enum class FieldType { scalar, vector, tensor };

struct ParticleField {
  std::string name;
  FieldType type = FieldType::scalar;
  std::span<const double> values;  // particle-major: values[p·size + c]
};

// When a snapshot was taken: both γ_a and the physical time are stored; the XDMF's time is one of
// them (TimeAxis).
struct SnapshotInstant {
  long step = 0;
  double axial_strain = 0.0;  // γ_a
  double time = 0.0;          // [s]
};

// The XDMF's time: γ_a for a specimen, as in the FEM's pvd, so that the two open side by side; the
// physical time for a run without a platen (the clamped plate), whose γ_a stays 0.
enum class TimeAxis { axial_strain, time };

class ParticleSnapshots {
 public:
  // A new file stores the scene text and the program version; `resume_after_step` reopens an
  // existing one and drops the snapshots written after that step.
  ParticleSnapshots(const std::filesystem::path& h5, const std::string& scene_text, const std::string& version,
                    TimeAxis axis);
  ParticleSnapshots(const std::filesystem::path& h5, long resume_after_step, TimeAxis axis);

  // positions: 2 values per particle (x, y). The particle count is that of the first snapshot.
  void write(const SnapshotInstant& at, std::span<const double> positions, std::span<const ParticleField> fields);

 private:
  struct Entry {
    SnapshotInstant at;
    std::size_t particles;
    std::vector<std::pair<std::string, FieldType>> fields;
  };
  void write_vertices(std::size_t particles);
  void write_xdmf() const;
  Hdf5File file_;
  std::filesystem::path xdmf_;
  TimeAxis axis_;
  std::vector<Entry> entries_;
};

}  // namespace crushband::io
