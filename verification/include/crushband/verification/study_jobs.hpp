#pragma once
// A study's solver runs outside the study: N at a time as child processes (`verify --jobs N`), or
// as shell lines to run anywhere (`verify --plan FILE`: GNU parallel, a Slurm array). Either way
// the runs land in the study's cache folders, where run_case then finds them finished.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "crushband/verification/studies.hpp"

namespace crushband::verification {

// The runs the cache does not hold finished, o.jobs at a time, each a `crushband run|fem` child of
// o.program with cores/o.jobs threads (OMP_NUM_THREADS, and --threads for the FEM) and its output
// in <run folder>.log. A signal (SIGINT, SIGTERM) is passed on to the children, which stop with a
// checkpoint; then StudyInterrupted. A run that ends unfinished stops further launches and, once
// the running ones end, throws naming its log. Returns the number of runs made.
std::size_t make_runs_in_child_processes(const std::vector<StudyRun>& runs, const SuiteOptions& o);

// One shell line per run the cache does not hold finished, `program` first, every word quoted for
// a POSIX shell; the paths as the options give them (run the lines from the folder the study is
// run from). Returns the number of lines.
std::size_t write_plan(const std::filesystem::path& file, const std::vector<StudyRun>& runs, const std::string& program);

// `word` as one word of a POSIX shell: unchanged when it holds only safe characters, else in
// single quotes (a ' inside as '\'').
std::string shell_quoted(const std::string& word);

}  // namespace crushband::verification
