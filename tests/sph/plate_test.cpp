// The clamped plate of Gray, Monaghan & Swift (2001), cases/oscillating_plate.toml: its period
// against thin-plate theory, its clamp, and the artificial stress pair term it needs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "crushband/scene/scene.hpp"
#include "crushband/sph/artificial_stress.hpp"
#include "crushband/sph/solver.hpp"

using namespace crushband;

namespace {

// The shipped plate at a coarse resolution and a small amplitude (linear theory's regime).
scene::Scene coarse_plate(const std::vector<std::string>& more = {}) {
  std::vector<std::string> set = {"sph.delta=4e-3", "loading.tip_speed=0.5", "loading.end_time=0.4"};
  set.insert(set.end(), more.begin(), more.end());
  return scene::load_scene(std::filesystem::path(CRUSHBAND_SOURCE_DIR) / "cases" / "oscillating_plate.toml", set);
}

// Thin-plate theory in plane strain: ω² = E H² k⁴ / (12 ρ (1 − ν²)), kL = 1.875.
double theory_period(const scene::Scene& s) {
  const auto& p = s.model.parameters;
  const double k = 1.875 / s.geometry.plate->length, H = s.geometry.plate->thickness;
  return 2.0 * std::numbers::pi / std::sqrt(p.E * H * H * std::pow(k, 4) / (12.0 * p.rho0 * (1.0 - p.nu * p.nu)));
}

}  // namespace

// R is −ε times the tensile part of A: zero for a compressive A, −εA for a tensile one, and for a
// mixed one −ε σ₁ e₁e₁ᵀ of its tensile principal direction (here at 30°); the pair is then
// m f⁴ (R_i + R_j)·g, and ε = 0 adds exactly nothing.
TEST(ArtificialStress, ActsOnTheTensilePrincipalStressesOnly) {
  using sph::artificial_stress;
  const Eigen::Matrix2d compressive{{-3.0, 0.5}, {0.5, -1.0}}, tensile{{3.0, 0.5}, {0.5, 1.0}};
  EXPECT_EQ(artificial_stress(compressive, 0.3).norm(), 0.0);
  EXPECT_LT((artificial_stress(tensile, 0.3) + 0.3 * tensile).norm(), 1e-14 * tensile.norm());
  const double c = std::cos(std::numbers::pi / 6.0), s = std::sin(std::numbers::pi / 6.0);
  const Eigen::Vector2d e1(c, s), e2(-s, c);
  const Eigen::Matrix2d mixed = 2.0 * e1 * e1.transpose() - 5.0 * e2 * e2.transpose();
  EXPECT_LT((artificial_stress(mixed, 0.3) + 0.3 * 2.0 * e1 * e1.transpose()).norm(), 1e-14);
  const Eigen::Vector2d g(0.7, -0.2), pair = sph::artificial_stress_pair(2.0, tensile, mixed, 0.5, g);
  EXPECT_LT((pair - 2.0 * 0.0625 * (tensile + mixed) * g).norm(), 1e-14);
  EXPECT_EQ(sph::artificial_stress_pair(2.0, artificial_stress(tensile, 0.0), artificial_stress(mixed, 0.0), 0.5, g).norm(),
            0.0);
}

// At Δ = H/5: the tip crosses zero again at half the period (it starts there, moving up), within
// 3 % of thin-plate theory (the bound; measured 0.4 %). Finer lattices with an even number
// of rows are much softer (26 % long at H/10, docs/model.md §3): this pins the coarse case only.
TEST(ClampedPlate, PeriodMatchesThinPlateTheory) {
  const scene::Scene scene = coarse_plate();
  sph::Solver solver(scene);
  double previous = 0.0, half_period = 0.0;
  while (!solver.finished() && half_period == 0.0) {
    solver.step();
    const double y = solver.measures().tip_deflection;
    if (previous > 0.0 && y <= 0.0) half_period = solver.time() - solver.time_step() * y / (y - previous);
    previous = y;
  }
  const double period = 2.0 * half_period, theory = theory_period(scene);
  EXPECT_NEAR(period / theory, 1.0, 0.03) << "period " << period << " s, theory " << theory << " s";
}

// At the first peak of the tip (a quarter period), the plate inside the clamp has hardly moved:
// its particles beyond one kernel support (2h) from the clamp's face stay within 2 % of the tip's
// deflection of where they started (a clamp that let the root rotate by θ would move them by
// θ·x, of the order of the tip deflection times x/L ≥ 0.05 here).
TEST(ClampedPlate, ClampHoldsThePlate) {
  const scene::Scene scene = coarse_plate({"loading.end_time=0.06"});
  sph::Solver solver(scene);
  const Eigen::Matrix2Xd start = solver.particles().x;
  while (!solver.finished()) solver.step();
  const sph::Particles& p = solver.particles();
  const double tip = std::abs(solver.measures().tip_deflection), reach = 2.0 * solver.smoothing_length();
  double clamped = 0.0;
  for (int i = 0; i < int(p.domain); ++i)
    if (start(0, i) < -reach) clamped = std::max(clamped, (p.x.col(i) - start.col(i)).norm());
  EXPECT_GT(tip, 0.01);  // the tip has moved by about its amplitude, ~2 cm
  EXPECT_LT(clamped, 0.02 * tip) << "clamped plate moved " << clamped << " m, tip " << tip << " m";
}
