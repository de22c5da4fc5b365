// Specimen generation: the paper's Tuffeau count, notch cut-out, left–right symmetry, platen
// layers filling the kernel support.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "crushband/sph/specimen.hpp"

using namespace crushband;

TEST(Specimen, TuffeauMatchesThePapersParticleCount) {
  // 70 × 140 mm at Δ = 2 mm: 35 × 70 = 2450 domain particles; with 4 layers per platen, 280
  // dummies, 2730 in all (paper §4.3, docs/model.md §9).
  const auto s = sph::generate_specimen({0.070, 0.140, std::nullopt}, 2e-3, 4);
  EXPECT_EQ(s.domain_count, 2450);
  EXPECT_EQ(s.positions.cols(), 2730);
  EXPECT_EQ(std::count(s.kind.begin(), s.kind.end(), sph::ParticleKind::top_platen), 140);
  EXPECT_NEAR(s.positions.row(0).minCoeff(), -0.035 + 1e-3, 1e-15);
}

TEST(Specimen, NotchesAreCutSymmetricallyAndTheNeckIsNarrower) {
  scene::Geometry g{18.4e-3, 38.1e-3, scene::Notch{2e-3, 2e-3}};
  const auto notched = sph::generate_specimen(g, 0.5e-3, 3);
  g.notch.reset();
  const auto plain = sph::generate_specimen(g, 0.5e-3, 3);
  EXPECT_LT(notched.domain_count, plain.domain_count);
  std::printf("Bentheim at 0.5 mm: %ld domain + %ld dummy particles (plain: %ld domain)\n", notched.domain_count,
              long(notched.positions.cols()) - notched.domain_count, plain.domain_count);
  // Mirror x → −x maps the particle set onto itself.
  for (Eigen::Index i = 0; i < notched.positions.cols(); ++i) {
    const Eigen::Vector2d mirror(-notched.positions(0, i), notched.positions(1, i));
    double nearest = INFINITY;
    for (Eigen::Index j = 0; j < notched.positions.cols(); ++j)
      nearest = std::min(nearest, (notched.positions.col(j) - mirror).norm());
    ASSERT_LT(nearest, 1e-12);
  }
  // No domain particle inside a notch: at mid-height the outermost column is gone on both sides.
  const double mid = 0.5 * notched.height;
  double widest_at_mid = 0.0;
  for (Eigen::Index i = 0; i < notched.domain_count; ++i)
    if (std::abs(notched.positions(1, i) - mid) < 0.5e-3) widest_at_mid = std::max(widest_at_mid, std::abs(notched.positions(0, i)));
  EXPECT_LT(widest_at_mid, 0.5 * notched.width - 2e-3 + 0.5e-3);
}

TEST(Specimen, PlatenLayersFillTheKernelSupport) {
  const double delta = 0.5e-3, kh = 1.5;
  const auto s = sph::generate_specimen({18.4e-3, 38.1e-3, std::nullopt}, delta, long(std::ceil(2 * kh)));
  // Lattice rows within 2h of the bottom domain row (y = Δ/2) all exist: the lowest dummy row
  // is at least 2h below it, and less than 2h + Δ (no layer more than needed).
  double lowest = INFINITY;
  for (Eigen::Index i = s.domain_count; i < s.positions.cols(); ++i) lowest = std::min(lowest, s.positions(1, i));
  const double reach = 0.5 * delta - lowest;
  EXPECT_GE(reach, 2 * kh * delta - 1e-12);
  EXPECT_LT(reach, 2 * kh * delta + delta);
}
