// Nonlocal operators on a square lattice (docs/model.md §3): the normalised integral average keeps a
// constant field at free surfaces where the raw sum does not; the Morris Laplacian is exact (to
// rounding) for linear fields and reproduces a quadratic's Laplacian in the interior up to the
// lattice's discrete error at k_h = 1.5.
#include <gtest/gtest.h>

#include <vector>

#include "crushband/sph/nonlocal.hpp"

using namespace crushband::sph;

namespace {
struct Lattice {
  Positions<2> x;
  std::vector<double> volume;
  int n;
};

Lattice square(int nx, double delta) {
  Lattice l{Positions<2>(2, nx * nx), std::vector<double>(std::size_t(nx * nx), delta * delta), nx * nx};
  for (int j = 0; j < nx; ++j)
    for (int i = 0; i < nx; ++i) l.x.col(j * nx + i) << (i + 0.5) * delta, (j + 0.5) * delta;
  return l;
}

bool interior(const Eigen::Vector2d& p, double lo, double hi) {
  return p.minCoeff() > lo && p.maxCoeff() < hi;
}

// A 30×30 lattice at Δ = 1 mm, k_h = 1.5, with its cell list.
class Nonlocal : public ::testing::Test {
 protected:
  Nonlocal() : l(square(30, delta)), w(1.5 * delta) { neighbours.build(l.x, w.support());
    neighbours.evaluate_kernel(l.x, w);
  }
  const double delta = 1e-3;
  Lattice l;
  WendlandC2<2> w;
  NeighbourList<2> neighbours;
};
}  // namespace

TEST_F(Nonlocal, NormalisedAverageKeepsConstantsAtFreeSurfaces) {
  const std::vector<double> one(std::size_t(l.n), 2.5e-3);
  std::vector<double> normalised(std::size_t(l.n)), raw(std::size_t(l.n));
  integral_average<2>(w, neighbours, l.n, l.volume, one, true, normalised);
  integral_average<2>(w, neighbours, l.n, l.volume, one, false, raw);
  for (int i = 0; i < l.n; ++i) EXPECT_NEAR(normalised[i], 2.5e-3, 1e-17);
  // Raw sum: the lattice sum Σ W V ≈ 1 in the interior (1.005 at k_h = 1.5), lower at an edge and
  // lower still at a corner, where the support is truncated: the free surface lowers ε̄.
  const double interior = raw[15 * 30 + 15] / 2.5e-3, edge = raw[15] / 2.5e-3, corner = raw[0] / 2.5e-3;
  std::printf("raw lattice sum: interior %.4f, edge %.4f, corner %.4f\n", interior, edge, corner);
  EXPECT_NEAR(interior, 1.0, 1e-2);
  EXPECT_LT(edge, 0.8 * interior);
  EXPECT_LT(corner, 0.8 * edge);
}

TEST_F(Nonlocal, MorrisLaplacianOfLinearAndQuadraticFields) {
  std::vector<double> linear(std::size_t(l.n)), quadratic(std::size_t(l.n)), lap(std::size_t(l.n));
  for (int i = 0; i < l.n; ++i) {
    const double x = l.x(0, i), y = l.x(1, i);
    linear[std::size_t(i)] = 3.0 * x - 2.0 * y;
    quadratic[std::size_t(i)] = x * x + 2.0 * y * y;  // ∇² = 6
  }
  const double lo = 2 * w.support(), hi = 30 * delta - lo;
  morris_laplacian<2>(neighbours, l.x, l.n, l.volume, linear, lap);
  for (int i = 0; i < l.n; ++i) {
    if (interior(l.x.col(i), lo, hi)) {
      EXPECT_NEAR(lap[std::size_t(i)], 0.0, 1e-9);
    }
  }
  morris_laplacian<2>(neighbours, l.x, l.n, l.volume, quadratic, lap);
  double worst = 0.0;
  for (int i = 0; i < l.n; ++i)
    if (interior(l.x.col(i), lo, hi)) worst = std::max(worst, std::abs(lap[std::size_t(i)] / 6.0 - 1.0));
  std::printf("Morris Laplacian of x^2 + 2y^2 on the lattice interior: max relative error %.3e\n", worst);
  EXPECT_LT(worst, 1e-2);  // the lattice's discrete floor at k_h = 1.5 (measured 2.6e-3)
}
