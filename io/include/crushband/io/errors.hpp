#pragma once
// The two ways a file can fail a run, kept apart so the command line can say which: a file that
// does not hold what it should (corrupted, cut short, foreign or non-finite values), and a write
// that the system refused (disk full, no permission). Both name the file and the reason.
#include <stdexcept>

namespace crushband::io {

class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace crushband::io
