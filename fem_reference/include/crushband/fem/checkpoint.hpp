#pragma once
// The checkpoint of an FEM run (DIR/checkpoint): enough to continue the load path as if it had
// never stopped. A boost archive of the scene text, the run's progress and the solver's
// committed state, after a header with the archive's CRC-32 and length; written to a temporary
// file and renamed, so a crash never leaves half a checkpoint.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "crushband/fem/gradient_damage.hpp"
#include "crushband/scene/scene.hpp"

namespace crushband::fem {

// What a run keeps besides the solver.
struct RunProgress {
  LoadPathState path;       // path.steps is also the step of the curve's last row
  double next_output = 0.0;  // γ_a of the next VTU output
  std::vector<std::pair<double, std::string>> outputs;  // (γ_a, VTU file) of the pvd so far
  double peak_differential_stress = 0.0, strain_at_peak = 0.0;
  double max_ekin_over_wext = 0.0;  // largest E_kin/W_ext of a curve row
  double max_ekin_over_work = 0.0;  // largest E_kin/(W_ext + W_cp) of a curve row
  double wall_seconds = 0.0;  // of all sessions up to the checkpoint

  // Whether γ_a = `strain` has reached next_output; if so, next_output moves to the first multiple
  // of `interval` beyond it, so a step longer than the interval writes one output, and the steps
  // after it none until the next multiple (not one each until the schedule catches up).
  bool output_due(double strain, double interval);
};

void write_checkpoint(const std::filesystem::path& file, const scene::Scene& scene,
                      const GradientDamageSolver& solver, const RunProgress& progress);

// Restores `solver` (built from `scene`) and returns the progress. scene::InputError names the
// file for a corrupted checkpoint (header, length or checksum wrong, archive unreadable) and for
// one written for another scene.
RunProgress read_checkpoint(const std::filesystem::path& file, const scene::Scene& scene,
                            GradientDamageSolver& solver);

}  // namespace crushband::fem
