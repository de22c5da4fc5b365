// The stability suite's measures: the explicit gradient form on the particle-scale mode, what it
// does to ε̄ in a run, the solver's warning threshold, and the Courant trial.
#include <gtest/gtest.h>

#include <cmath>

#include "crushband/scene/scene.hpp"
#include "crushband/verification/kernel_moments.hpp"
#include "crushband/verification/stability.hpp"

using namespace crushband;
using namespace crushband::verification;

namespace {
const std::filesystem::path scene_file = std::filesystem::path(CRUSHBAND_SOURCE_DIR) / "cases" / "bentheim_notched.toml";
}

// Two code paths agree: the Morris operator applied on a block and the lattice sum of the kernel.
TEST(Stability, CheckerboardFactorIsOnePlusLSquaredTimesTheLatticeEigenvalue) {
  const double lambda = lattice_moments(2, 1.5).checkerboard_eigenvalue;
  const double ratios[] = {0.25, 0.5, 1.0, 3.0};
  for (const CheckerboardFactor& f : checkerboard_factors(1.5, ratios)) {
    EXPECT_NEAR(f.interior, 1.0 + f.l_over_delta * f.l_over_delta * lambda, 1e-12);
    EXPECT_GT(f.edge, f.interior);  // the truncated kernel at the edge removes neighbours
  }
  // The sign flips just above l² = A2 (l = 0.559Δ) and the mode is amplified beyond 0.83Δ.
  const double around[] = {0.559, 0.6, 0.82, 0.84};
  const auto f = checkerboard_factors(1.5, around);
  EXPECT_GT(f[0].interior, 0.0);
  EXPECT_LT(f[1].interior, 0.0);
  EXPECT_GT(f[2].interior, -1.0);
  EXPECT_LT(f[3].interior, -1.0);
}

// In a run with ε_eq from the first step (driver "total"), l = 3Δ roughens ε̄ by about the mode's
// factor |1 − 9·2.9| ≈ 25, l = 0.5Δ smooths it; the solver's check reports the same factor.
TEST(Stability, GradientFormAmplifiesParticleNoiseInARunBeyondTheThreshold) {
  auto scene = [&](double l) {
    const std::vector<std::string> set = {"sph.delta=1.0e-3", "damage.model=\"gradient\"", "damage.driver=\"total\"",
                                          "damage.l_over_delta=" + std::to_string(l), "loading.platen_speed=2.0e-3"};
    return scene::load_scene(scene_file, set);
  };
  const NoiseAmplification smooth = gradient_noise_in_run(scene(0.5), 400);
  const NoiseAmplification rough = gradient_noise_in_run(scene(3.0), 400);
  std::printf("roughness of eps_bar over eps_eq: l = 0.5 delta %.3f (mode factor %.3f), l = 3 delta %.3f (%.3f)\n",
              smooth.roughness_ratio, smooth.predicted, rough.roughness_ratio, rough.predicted);
  EXPECT_LT(smooth.roughness_ratio, 1.0);
  EXPECT_GT(rough.roughness_ratio, 5.0);
  EXPECT_LE(rough.roughness_ratio, rough.predicted * 1.05);  // no mode is amplified more than the checkerboard
  EXPECT_GT(smooth.solver_factor, 0.0);
  EXPECT_NEAR(rough.solver_factor, 1.0 - 9.0 * 2.899, 0.05);
}

TEST(Stability, CourantTrialFindsTheElasticSceneStableAtThePapersC0AndUnstableFarAbove) {
  const scene::Scene s = scene::load_scene(scene_file, std::vector<std::string>{"sph.delta=1.0e-3"});
  const CourantTrial paper = courant_trial(s, 0.1, 600), far = courant_trial(s, 3.0, 600);
  EXPECT_TRUE(paper.stable) << paper.diagnostic;
  EXPECT_LT(paper.max_speed_over_wave_speed, 1e-3);
  EXPECT_FALSE(far.stable);
  EXPECT_FALSE(far.diagnostic.empty());
}
