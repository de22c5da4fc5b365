#pragma once
// The program's version and the commit it was built from, for `--version` and for every output
// that records what wrote it. Defined in a source generated at build time, so a new commit
// recompiles one file only.
#include <string_view>

namespace crushband {

// The project version from CMakeLists.txt, e.g. "0.1.0".
std::string_view version();
// `git describe --always --dirty` of the source tree at the last build, e.g. "979c7f5-dirty";
// "unknown" when the sources are not a git checkout.
std::string_view commit();

}  // namespace crushband
