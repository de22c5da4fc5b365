#pragma once
// A temporary folder of this test process's own, removed when the process ends: ctest runs tests
// as parallel processes, so a fixed /tmp path would be shared between them.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>
#include <utility>

namespace crushband::testing {

inline const std::filesystem::path& scratch_dir() {
  static const struct Scratch {
    std::filesystem::path dir;
    explicit Scratch(std::filesystem::path d) : dir(std::move(d)) { std::filesystem::create_directories(dir); }
    ~Scratch() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  } scratch{std::filesystem::temp_directory_path() / ("crushband_test_" + std::to_string(::getpid()))};
  return scratch.dir;
}

}  // namespace crushband::testing
