#pragma once
#include <filesystem>
#include <string>

namespace crushband::io {

// A small text file (a run's scene.toml, summary.json, a kept curve) written whole or not at all:
// through a temporary file and a rename; WriteError naming the file.
void write_text_file(const std::filesystem::path& file, const std::string& text);

}  // namespace crushband::io
