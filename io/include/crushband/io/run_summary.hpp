#pragma once
// summary.json: what a run folder holds and how its run ended, for scripts and the study cache
// (docs/outputs.md). Written when the run starts (status "running": a run killed outright keeps
// that) and again when it ends, each time whole (a temporary file renamed over the old one).
#include <chrono>
#include <exception>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "crushband/io/run_folder.hpp"

namespace crushband::io {

struct RunRecord {
  std::string solver;                // "sph" or "fem"
  std::string scene_name, scene_file;
  std::string version, commit;
  // running, finished, step_limit (--steps), interrupted (with the signal), unstable, stopped
  // (FEM: no load step converged), failed (an error, e.g. a full disk); `reason` says why for
  // all but finished.
  std::string status = "running";
  std::string reason;
  double wall_seconds = 0.0;
  long steps = 0;
  double target_strain = 0.0, final_strain = 0.0;       // γ_a
  double peak_differential_stress = 0.0;                // q_d [Pa]
  double strain_at_peak = 0.0;                          // γ_a
  double max_ekin_over_wext = 0.0;                      // largest E_kin/W_ext at an output
  // largest E_kin/(W_ext + W_cp) at an output; NaN read from a summary written before it existed
  double max_ekin_over_work = std::numeric_limits<double>::quiet_NaN();
  long size = 0;                                        // particles (SPH) or dofs (FEM)
  long processes = 1;                                   // MPI processes (FEM under mpirun)
  // Wall time by phase of the last invocation (FEM: of the run, SPH: of its step), in the run's
  // order; absent when empty.
  std::vector<std::pair<std::string, double>> phase_seconds;
};

void write_run_record(const std::filesystem::path& file, const RunRecord& record);
// Throws FormatError when the file is missing, not JSON or lacks a field.
RunRecord read_run_record(const std::filesystem::path& file);

// A run in its owned folder (RunFolder) with summary.json kept: the scene text written for a new
// run, status "running" from the start, and the end's status written by end() or, when the run
// throws, by end_after_error(). A resumed run adds its wall time to the earlier invocations'.
class OwnedRun {
 public:
  struct Start {
    std::filesystem::path dir;
    bool resume = false, overwrite = false;
    std::string scene_text;
    RunRecord identity;  // solver, scene, version, commit, target strain
  };
  explicit OwnedRun(const Start& start);
  // `measured` holds the run's measures; status and reason as RunRecord says.
  void end(RunRecord measured, const std::string& status, const std::string& reason) const;
  // The same when the run stops with `error`, which is what the caller goes on to report: a record
  // that cannot be written then (the disk that is full) is left as it was.
  void end_after_error(const RunRecord& measured, const std::string& status, const std::exception& error) const;
  // The identity and earlier wall time, to fill with the measures for end().
  const RunRecord& record() const { return started_; }

 private:
  RunFolder folder_;
  RunRecord started_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace crushband::io
