#include "crushband/io/particle_snapshots.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace crushband::io {

namespace {
std::size_t components(FieldType t) { return t == FieldType::scalar ? 1 : t == FieldType::vector ? 3 : 6; }
const char* xdmf_type(FieldType t) {
  return t == FieldType::scalar ? "Scalar" : t == FieldType::vector ? "Vector" : "Tensor6";
}
std::string group_name(long step) {
  char name[40];
  std::snprintf(name, sizeof name, "/snapshots/step_%09ld", step);
  return name;
}
std::filesystem::path xdmf_path(const std::filesystem::path& h5) {
  std::filesystem::path p = h5;
  return p.replace_extension(".xdmf");
}
}  // namespace

ParticleSnapshots::ParticleSnapshots(const std::filesystem::path& h5, const std::string& scene_text,
                                     const std::string& version)
    : file_(h5, Hdf5File::Mode::create), xdmf_(xdmf_path(h5)) {
  file_.write_attribute("/", "scene", scene_text);
  file_.write_attribute("/", "crushband_version", version);
  file_.flush();
  write_xdmf();
}

ParticleSnapshots::ParticleSnapshots(const std::filesystem::path& h5, long resume_after_step)
    : file_(h5, Hdf5File::Mode::append), xdmf_(xdmf_path(h5)) {
  if (!file_.exists("/snapshots")) return;
  for (const std::string& name : file_.children("/snapshots")) {
    const std::string group = "/snapshots/" + name;
    const long step = std::stol(file_.read_attribute(group, "step"));
    if (step > resume_after_step) {
      file_.remove(group);
      continue;
    }
    Entry e{step, std::stod(file_.read_attribute(group, "time")), 0, {}};
    e.particles = file_.read(group + "/position").size() / 2;
    for (const std::string& field : file_.children(group)) {
      if (field == "position") continue;
      const std::size_t n = file_.read(group + "/" + field).size() / e.particles;
      e.fields.emplace_back(field, n == 1 ? FieldType::scalar : n == 3 ? FieldType::vector : FieldType::tensor6);
    }
    entries_.push_back(std::move(e));
  }
  file_.flush();
  write_xdmf();
}

void ParticleSnapshots::write(long step, double time, std::span<const double> positions,
                              std::span<const ParticleField> fields) {
  const std::string group = group_name(step);
  const std::size_t n = positions.size() / 2;
  Entry e{step, time, n, {}};
  file_.write(group + "/position", positions, {n, 2});
  for (const ParticleField& f : fields) {
    const std::size_t c = components(f.type);
    if (f.values.size() != n * c) throw std::logic_error("snapshot field " + f.name + " has the wrong size");
    file_.write(group + "/" + f.name, f.values, c == 1 ? std::vector<std::size_t>{n} : std::vector<std::size_t>{n, c});
    e.fields.emplace_back(f.name, f.type);
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", time);
  file_.write_attribute(group, "time", text);
  file_.write_attribute(group, "step", std::to_string(step));
  file_.flush();
  entries_.push_back(std::move(e));
  write_xdmf();
}

void ParticleSnapshots::write_xdmf() const {
  const std::filesystem::path tmp = xdmf_.string() + ".tmp";
  {
    std::ofstream x(tmp);
    const std::string h5 = file_.file().filename().string();
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const Entry& e : entries_) {
      const std::string group = group_name(e.step);
      x << "<Grid Name=\"step_" << e.step << "\" GridType=\"Uniform\">\n"
        << "  <Time Value=\"" << e.time << "\"/>\n"
        << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << e.particles << "\"/>\n"
        << "  <Geometry GeometryType=\"XY\"><DataItem Dimensions=\"" << e.particles
        << " 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << group
        << "/position</DataItem></Geometry>\n";
      for (const auto& [name, type] : e.fields) {
        x << "  <Attribute Name=\"" << name << "\" AttributeType=\"" << xdmf_type(type)
          << "\" Center=\"Node\"><DataItem Dimensions=\"" << e.particles;
        if (type != FieldType::scalar) x << " " << components(type);
        x << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << group << "/" << name
          << "</DataItem></Attribute>\n";
      }
      x << "</Grid>\n";
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
    if (!x) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, xdmf_);
}

}  // namespace crushband::io
