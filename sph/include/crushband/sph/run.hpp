#pragma once
// A whole SPH run of a scene (cases/README.md, "Output of crushband run"): the force curve,
// particle snapshots (HDF5 + XDMF), checkpoints, figures and a progress line. Ctrl-C stops at the
// end of the current step and writes the state and a checkpoint that --resume continues.
#include <filesystem>
#include <string>

#include "crushband/scene/scene.hpp"

namespace crushband::sph {

struct RunOptions {
  std::filesystem::path out;  // output directory
  bool resume = false;        // continue from out/checkpoint.h5
  long max_steps = -1;        // stop after this many steps of this invocation (smoke runs); -1: to the end
  bool figures = true;
  std::string version;        // stored in every output
};

struct RunSummary {
  long steps = 0, particles = 0, domain_particles = 0;
  double wall_seconds = 0.0;
  double peak_differential_stress = 0.0, strain_at_peak = 0.0;  // q_d [Pa], γ_a
  double max_quasi_static = 0.0;                                // largest E_kin/W_ext at an output
  double final_strain = 0.0;
  bool interrupted = false;  // Ctrl-C
};

RunSummary run(const scene::Scene& scene, const RunOptions& options);

// Particle-steps per second of the scene's solver on `threads` threads, timed over `steps` steps
// after a warm-up (domain and dummy particles counted).
double particle_steps_per_second(const scene::Scene& scene, long steps, int threads);

}  // namespace crushband::sph
