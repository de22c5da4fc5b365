#pragma once
// A run's output folder, owned while this object lives: an exclusive lock (flock on DIR/.lock)
// keeps a second run out, and a folder that already holds a run is used only to resume that run
// or, when asked, cleared first, stale figures included. A folder that holds anything else is
// never cleared. Shared by the SPH and FEM runs and the studies.
#include <filesystem>
#include <stdexcept>

namespace crushband::io {

class FolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunFolder {
 public:
  enum class Use { fresh, overwrite, resume };
  RunFolder(const std::filesystem::path& dir, Use use);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  void take_lock();
  std::filesystem::path dir_;
  int lock_ = -1;
};

// Whether the folder holds the files of a crushband run (its scene.toml or summary.json).
bool holds_run(const std::filesystem::path& dir);

}  // namespace crushband::io
