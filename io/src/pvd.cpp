#include "crushband/io/pvd.hpp"

#include <fstream>
#include <stdexcept>

namespace crushband::io {

void write_pvd(const std::filesystem::path& file, const std::vector<std::pair<double, std::string>>& entries) {
  std::ofstream out(file);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [time, name] : entries) out << "  <DataSet timestep=\"" << time << "\" file=\"" << name << "\"/>\n";
  out << "</Collection>\n</VTKFile>\n";
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

}  // namespace crushband::io
