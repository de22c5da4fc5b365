#include "crushband/io/run_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace crushband::io {

namespace fs = std::filesystem;

namespace {
constexpr const char* lock_name = ".lock";

bool empty_but_lock(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename() != lock_name) return false;
  return true;
}

void clear_but_lock(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename() != lock_name) fs::remove_all(entry.path());
}
}  // namespace

bool holds_run(const fs::path& dir) { return fs::exists(dir / "scene.toml") || fs::exists(dir / "summary.json"); }

RunFolder::RunFolder(const fs::path& dir, Use use) : dir_(dir) {
  if (dir.empty()) throw FolderError("the output folder is an empty path; name a folder (or leave --out out)");
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw FolderError(dir.string() + ": cannot use as the output folder: " +
                      (error ? error.message() : std::string("not a folder")));
  take_lock();
  const std::string name = dir.string();
  if (use == Use::resume) {
    if (!holds_run(dir)) throw FolderError(name + ": holds no run to resume (no scene.toml)");
    return;
  }
  if (empty_but_lock(dir)) return;
  if (!holds_run(dir))
    throw FolderError(name + ": the folder holds files but no crushband run; choose an empty or new folder");
  if (use == Use::fresh)
    throw FolderError(name + ": holds a run already; continue it with --resume " + name +
                      ", replace it with --overwrite, or choose another --out");
  clear_but_lock(dir);
}

void RunFolder::take_lock() {
  const fs::path file = dir_ / lock_name;
  lock_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_ < 0) throw FolderError(file.string() + ": cannot open the folder's lock: " + std::strerror(errno));
  if (::flock(lock_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_);
    lock_ = -1;
    throw FolderError(dir_.string() + ": another crushband run is writing into this folder; wait for it to end or "
                                      "choose another --out");
  }
}

RunFolder::~RunFolder() {
  if (lock_ >= 0) ::close(lock_);  // closing releases the flock
}

}  // namespace crushband::io
