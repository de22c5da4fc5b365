#pragma once
// `crushband verify SUITE`: the verification studies as library code. Every suite writes CSV
// tables and gnuplot PNGs into its directory and returns a short summary.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace crushband::verification {

struct SuiteOptions {
  std::filesystem::path out = "out/verify";  // each suite writes into out/<suite>
  std::filesystem::path cases = "cases";     // the shipped scene files the studies start from
  std::filesystem::path runs;                // solver runs, kept and reused (default out/runs)
  std::optional<double> final_strain;        // a shorter platen travel for the long studies (a cap)
  std::optional<double> speed_scale;         // a coarser SPH time scaling for the long studies
  std::vector<std::string> overrides;        // KEY=VALUE applied to every scene of the study
  bool figures = true;                       // also the figures of every solver run
  std::string version;
  std::string commit;              // of the build, in the summary.json of every run made in this process
  int jobs = 1;                    // solver runs at once: above 1, as child processes of `program`
  std::filesystem::path program;   // the crushband binary the child processes run
  std::string tier = "full";       // the paper suite's: "full" (the paper's settings) or "quick"
  bool fem = true;                 // the paper suite's FEM runs; without them its FEM cells stay empty
  bool collect = false;            // the paper suite scores the runs the cache holds finished, makes none
};

struct SuiteReport {
  std::vector<std::string> lines;  // the summary, one finding per line
  std::vector<std::filesystem::path> files;
};

// Ctrl-C or SIGTERM during a study: the runs finished so far are kept and reused by the next
// invocation, and the interrupted one resumes from its checkpoint.
class StudyInterrupted : public std::runtime_error {
 public:
  StudyInterrupted(const std::string& what, int signal_number)
      : std::runtime_error(what), signal_number(signal_number) {}
  int signal_number;  // SIGINT or SIGTERM
};

const std::vector<std::string>& suite_names();
// Throws InputError naming the suites when `name` is none of them.
void require_suite(const std::string& name);
SuiteReport run_suite(const std::string& name, const SuiteOptions& options);

SuiteReport kernel_suite(const SuiteOptions& options);
SuiteReport laplacian_suite(const SuiteOptions& options);
SuiteReport stability_suite(const SuiteOptions& options);
SuiteReport bandwidth_suite(const SuiteOptions& options);
SuiteReport compare_suite(const SuiteOptions& options);
SuiteReport resolution_suite(const SuiteOptions& options);
SuiteReport length_scale_suite(const SuiteOptions& options);
SuiteReport readings_suite(const SuiteOptions& options);
SuiteReport tradeoff_suite(const SuiteOptions& options);
SuiteReport paper_suite(const SuiteOptions& options);

}  // namespace crushband::verification
