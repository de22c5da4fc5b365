#include "crushband/io/particle_snapshots.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace crushband::io {

namespace {
std::size_t components(FieldType t) { return t == FieldType::scalar ? 1 : t == FieldType::vector ? 3 : 9; }
FieldType type_of(std::size_t components) {
  return components == 1 ? FieldType::scalar : components == 3 ? FieldType::vector : FieldType::tensor;
}
const char* xdmf_type(FieldType t) {
  return t == FieldType::scalar ? "Scalar" : t == FieldType::vector ? "Vector" : "Tensor";
}
std::string group_name(long step) {
  char name[40];
  std::snprintf(name, sizeof name, "/snapshots/step_%09ld", step);
  return name;
}
std::string exact(double value) {  // round-trips, so the XDMF time equals the curve's γ_a
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}
std::filesystem::path xdmf_path(const std::filesystem::path& h5) {
  std::filesystem::path p = h5;
  return p.replace_extension(".xdmf");
}
// One Polyvertex topology per particle count: element p is particle p.
const std::string vertices = "/vertices";
}  // namespace

ParticleSnapshots::ParticleSnapshots(const std::filesystem::path& h5, const std::string& scene_text,
                                     const std::string& version, TimeAxis axis)
    : file_(h5, Hdf5File::Mode::create), xdmf_(xdmf_path(h5)), axis_(axis) {
  file_.write_attribute("/", "scene", scene_text);
  file_.write_attribute("/", "crushband_version", version);
  file_.flush();
  write_xdmf();
}

ParticleSnapshots::ParticleSnapshots(const std::filesystem::path& h5, long resume_after_step, TimeAxis axis)
    : file_(h5, Hdf5File::Mode::append), xdmf_(xdmf_path(h5)), axis_(axis) {
  if (!file_.exists("/snapshots")) return;
  for (const std::string& name : file_.children("/snapshots")) {
    const std::string group = "/snapshots/" + name;
    const long step = std::stol(file_.read_attribute(group, "step"));
    if (step > resume_after_step) {
      file_.remove(group);
      continue;
    }
    Entry e{{step, std::stod(file_.read_attribute(group, "axial_strain")),
             std::stod(file_.read_attribute(group, "time"))},
            0,
            {}};
    e.particles = file_.read(group + "/position").size() / 2;
    for (const std::string& field : file_.children(group))
      if (field != "position") e.fields.emplace_back(field, type_of(file_.read(group + "/" + field).size() / e.particles));
    entries_.push_back(std::move(e));
  }
  file_.flush();
  write_xdmf();
}

void ParticleSnapshots::write_vertices(std::size_t particles) {
  if (!entries_.empty()) {
    if (entries_.front().particles != particles)
      throw std::logic_error("snapshot of " + std::to_string(particles) + " particles in a file of " +
                             std::to_string(entries_.front().particles));
    return;
  }
  std::vector<std::int64_t> index(particles);
  for (std::size_t p = 0; p < particles; ++p) index[p] = std::int64_t(p);
  file_.write(vertices, std::span<const std::int64_t>(index), {particles, 1});
}

void ParticleSnapshots::write(const SnapshotInstant& at, std::span<const double> positions,
                              std::span<const ParticleField> fields) {
  const std::string group = group_name(at.step);
  const std::size_t n = positions.size() / 2;
  write_vertices(n);
  Entry e{at, n, {}};
  file_.write(group + "/position", positions, {n, 2});
  for (const ParticleField& f : fields) {
    const std::size_t c = components(f.type);
    if (f.values.size() != n * c) throw std::logic_error("snapshot field " + f.name + " has the wrong size");
    file_.write(group + "/" + f.name, f.values, c == 1 ? std::vector<std::size_t>{n} : std::vector<std::size_t>{n, c});
    e.fields.emplace_back(f.name, f.type);
  }
  file_.write_attribute(group, "time", exact(at.time));
  file_.write_attribute(group, "axial_strain", exact(at.axial_strain));
  file_.write_attribute(group, "step", std::to_string(at.step));
  file_.flush();
  entries_.push_back(std::move(e));
  write_xdmf();
}

void ParticleSnapshots::write_xdmf() const {
  const std::filesystem::path tmp = xdmf_.string() + ".tmp";
  {
    std::ofstream x(tmp);
    const std::string h5 = file_.file().filename().string();
    // Dimensions as the dataset's shape: {rows} for a scalar, {rows, columns} otherwise.
    auto data_item = [&](std::size_t rows, std::size_t columns, const char* number, const std::string& path) {
      x << "<DataItem Dimensions=\"" << rows;
      if (columns > 0) x << " " << columns;
      x << "\" NumberType=\"" << number << "\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << path
        << "</DataItem>";
    };
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const Entry& e : entries_) {
      const std::string group = group_name(e.at.step);
      x << "<Grid Name=\"step_" << e.at.step << "\" GridType=\"Uniform\">\n"
        << "  <Time Value=\"" << exact(axis_ == TimeAxis::axial_strain ? e.at.axial_strain : e.at.time) << "\"/>\n"
        << "  <Information Name=\"time [s]\" Value=\"" << exact(e.at.time) << "\"/>\n"
        << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << e.particles
        << "\" NodesPerElement=\"1\">";
      data_item(e.particles, 1, "Int", vertices);
      x << "</Topology>\n  <Geometry GeometryType=\"XY\">";
      data_item(e.particles, 2, "Float", group + "/position");
      x << "</Geometry>\n";
      for (const auto& [name, type] : e.fields) {
        x << "  <Attribute Name=\"" << name << "\" AttributeType=\"" << xdmf_type(type) << "\" Center=\"Node\">";
        data_item(e.particles, type == FieldType::scalar ? 0 : components(type), "Float", group + "/" + name);
        x << "</Attribute>\n";
      }
      x << "</Grid>\n";
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
    if (!x) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, xdmf_);
}

}  // namespace crushband::io
