// The phases of the SPH step (docs/model.md §3): the per-phase timer, and the results of the step
// written phase by phase.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "crushband/scene/scene.hpp"
#include "solver_support.hpp"

namespace crushband::sph {
namespace {

// The phases tile each step (each timer runs from the end of the previous phase), so their sum is
// the time spent in step(); outside it the loop only counts, well under 1 % of a step of ~10⁵ pair
// visits. 5 % leaves room for the clock reads and for preemption between steps.
TEST(SolverPhases, PhaseTimesAddUpToTheWallTimeOfTheSteps) {
  Solver solver(testing::block("bentheim", 1e-3, 18, 38, -250e6));
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < 300; ++k) solver.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double total = 0.0;
  for (const PhaseTime& phase : solver.phase_times()) {
    EXPECT_GT(phase.seconds, 0.0) << phase.name << " was never timed";
    total += phase.seconds;
  }
  EXPECT_EQ(solver.phase_times().size(), 13u);
  EXPECT_LE(total, wall * (1.0 + 1e-9));
  EXPECT_GE(total, 0.95 * wall) << "phases " << total << " s, steps " << wall << " s";
  solver.reset_phase_times();
  for (const PhaseTime& phase : solver.phase_times()) EXPECT_EQ(phase.seconds, 0.0) << phase.name;
}

// A regression value, not physics: the step's results must not change when its code is
// restructured. Provenance: commit e0caf01 (before the step was split into phases), Release
// (-march=native, GCC 12), 1 and 2 threads, gives q_d,max = 6820114.7298406959 Pa over the first
// 3000 steps of the default scene at Δ = 1 mm (the scene's 0.5 mm takes 6–14 s here; at 1 mm,
// 3000 steps reach γ_a ≈ 4e-4 of elastic loading); the phase-structured step reproduces it bit
// for bit. 1e-10 relative allows another compiler's contraction of a multiply-add, not a changed
// term (a changed factor moves q_d by far more).
TEST(SolverPhases, DefaultSceneKeepsItsPeakDifferentialStress) {
  const std::string coarse[] = {"sph.delta=1e-3"};
  Solver solver(scene::load_scene(std::string(CRUSHBAND_SOURCE_DIR) + "/cases/bentheim_notched.toml", coarse));
  double peak = 0.0;
  for (int k = 0; k < 3000; ++k) {
    solver.step();
    peak = std::max(peak, solver.measures().differential_stress);
  }
  const double reference = 6820114.7298406959;
  EXPECT_NEAR(peak, reference, 1e-10 * reference) << "peak q_d " << std::to_string(peak);
}

}  // namespace
}  // namespace crushband::sph
