#pragma once
// A whole SPH run of a scene (docs/outputs.md): the force curve, particle snapshots (HDF5 + XDMF),
// checkpoints, figures, summary.json and a progress line. The run owns its folder (io::RunFolder)
// while it lasts. Ctrl-C or SIGTERM stops at the end of the current step and writes the state and
// a checkpoint that --resume continues.
#include <filesystem>
#include <string>
#include <vector>

#include "crushband/scene/scene.hpp"
#include "crushband/sph/solver.hpp"

namespace crushband::sph {

struct RunOptions {
  std::filesystem::path out;  // output directory
  bool resume = false;        // continue from out/checkpoint.h5
  long max_steps = -1;        // stop after this many steps of this invocation (smoke runs); -1: to the end
  bool figures = true;
  std::string version;        // stored in every output
  bool overwrite = false;     // clear a folder that holds an earlier run (never one that holds other files)
  std::string commit;         // git commit of the build, in summary.json
};

struct RunSummary {
  long steps = 0, particles = 0, domain_particles = 0;
  double wall_seconds = 0.0;
  double peak_differential_stress = 0.0, strain_at_peak = 0.0;  // q_d [Pa], γ_a
  double max_quasi_static = 0.0;                                // largest E_kin/W_ext at an output
  double max_ekin_over_work = 0.0;                              // largest E_kin/(W_ext + W_cp) at an output
  double final_strain = 0.0;
  bool interrupted = false;  // Ctrl-C or SIGTERM
  int stop_signal = 0;       // the signal that interrupted the run
  bool reached_end = false;  // the platen reached final_strain (not stopped by --steps or a signal)
  std::vector<PhaseTime> phases;  // wall time by phase of the step, of this invocation
};

RunSummary run(const scene::Scene& scene, const RunOptions& options);

struct BenchResult {
  double particle_steps_per_second = 0.0;  // domain and dummy particles counted
  // The same over the process's CPU time (std::clock): on a shared machine, free of the time the
  // process waited; with threads it counts every thread, their waits at barriers included.
  double cpu_particle_steps_per_second = 0.0;
  std::vector<PhaseTime> phases;           // wall time by phase over the timed steps
  long particles = 0;                      // domain and dummy
  // Growth of the resident set (Linux /proc/self/statm) from before the solver's construction to
  // after its warm-up, per particle: what the solver's arrays occupy once touched (0 elsewhere).
  double bytes_per_particle = 0.0;
};

// The scene's solver on `threads` threads, timed over `steps` steps after a warm-up.
BenchResult bench(const scene::Scene& scene, long steps, int threads);

}  // namespace crushband::sph
