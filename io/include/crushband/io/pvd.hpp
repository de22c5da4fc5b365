#pragma once
// ParaView's .pvd index of a series of VTK files, one (time, file) entry each.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace crushband::io {

void write_pvd(const std::filesystem::path& file, const std::vector<std::pair<double, std::string>>& entries);

}  // namespace crushband::io
