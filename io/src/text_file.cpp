#include "crushband/io/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "crushband/io/errors.hpp"

namespace crushband::io {

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    out.flush();
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::filesystem::remove(tmp);
      throw WriteError(file.string() + ": cannot write: " + reason);
    }
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace crushband::io
