#include "crushband/verification/particle_order.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace crushband::verification {
namespace {

struct Lattice {
  std::vector<double> x, y, volume;
  std::size_t centre = 0, corner = 0;
};

// n × n particles of spacing Δ = 1 and volume Δ², optionally displaced by a uniform jitter.
Lattice lattice(int n, double jitter = 0.0) {
  Lattice l;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> shift(-jitter, jitter);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (i == n / 2 && j == n / 2) l.centre = l.x.size();
      l.x.push_back(i + shift(random));
      l.y.push_back(j + shift(random));
      l.volume.push_back(1.0);
    }
  return l;
}

TEST(ParticleOrder, ARegularLatticeHasNoGradientOfUnityAndAShepardSumNearOne) {
  const Lattice l = lattice(21);
  const std::vector<std::size_t> at = {l.centre, l.corner};
  const auto sums = kernel_sums(l.x, l.y, l.volume, 1.5, at);
  EXPECT_LT(sums[0].gradient, 1e-12);  // the lattice is symmetric about its centre particle
  EXPECT_NEAR(sums[0].shepard, 1.0, 0.02);  // the lattice quadrature of ∫W = 1 at k_h = 1.5
  // At a corner only a quarter of the support holds particles (with the two edge rows and the
  // particle itself, which the continuous quarter counts by halves): the sum falls well below one,
  // and the gradient of unity is of order one. A free surface shows in both.
  EXPECT_LT(sums[1].shepard, 0.75);
  EXPECT_GT(sums[1].gradient, 0.3);
  // Both sums are linear in the volumes (m/ρ: a compacted set with the old volumes over-counts).
  const std::vector<double> half(l.volume.size(), 0.5);
  const auto halved = kernel_sums(l.x, l.y, half, 1.5, at);
  EXPECT_NEAR(halved[0].shepard, 0.5 * sums[0].shepard, 1e-14);
  EXPECT_NEAR(halved[1].gradient, 0.5 * sums[1].gradient, 1e-14);
}

TEST(ParticleOrder, TheShepardSumConvergesToOneAsTheSupportHoldsMoreParticles) {
  const Lattice l = lattice(41);
  const std::vector<std::size_t> at = {l.centre};
  const double coarse = std::abs(1.0 - kernel_sums(l.x, l.y, l.volume, 1.5, at)[0].shepard);
  const double fine = std::abs(1.0 - kernel_sums(l.x, l.y, l.volume, 3.0, at)[0].shepard);
  EXPECT_LT(fine, 0.25 * coarse);  // the lattice sum of a C2 kernel converges at least as (Δ/h)²
  EXPECT_LT(fine, 2e-3);
}

TEST(ParticleOrder, DisorderRaisesTheGradientOfUnity) {
  const Lattice ordered = lattice(21), disordered = lattice(21, 0.15);
  std::vector<std::size_t> interior;
  for (std::size_t i = 0; i < ordered.x.size(); ++i)
    if (std::abs(ordered.x[i] - 10.0) <= 6.0 && std::abs(ordered.y[i] - 10.0) <= 6.0) interior.push_back(i);
  const OrderSummary a = summarise(kernel_sums(ordered.x, ordered.y, ordered.volume, 1.5, interior));
  const OrderSummary b = summarise(kernel_sums(disordered.x, disordered.y, disordered.volume, 1.5, interior));
  EXPECT_EQ(a.particles, interior.size());
  EXPECT_LT(a.max_gradient, 1e-12);  // every interior particle of a lattice is a centre of symmetry
  EXPECT_GT(b.mean_gradient, 0.02);  // a 0.15Δ jitter: first order in the displacement over h
  EXPECT_GE(b.max_gradient, b.mean_gradient);
  EXPECT_GE(b.max_shepard_error, b.mean_shepard_error);
}

}  // namespace
}  // namespace crushband::verification
