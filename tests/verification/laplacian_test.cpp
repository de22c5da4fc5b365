// The Morris Laplacian's three error regimes (Quinlan, Basa & Lastiwka 2006; Fatehi & Manzari
// 2011): a discrete floor on a lattice at fixed k_h, the continuum O(h²) floor at fixed h, and
// growth as Δ shrinks on a disordered set; and the truncated kernel at a free surface.
#include <gtest/gtest.h>

#include <cmath>

#include "crushband/verification/laplacian.hpp"

using namespace crushband::verification;

namespace {
LaplacianError error(TestField f, int cells, double h, double disorder = 0.0, std::uint64_t seed = 7) {
  LaplacianSetup s;
  s.field = f;
  s.cells = cells;
  s.h = h;
  s.disorder = disorder;
  s.seed = seed;
  return morris_laplacian_error(s);
}
double order(const LaplacianError& coarse, const LaplacianError& fine) {
  return std::log(coarse.l2 / fine.l2) / std::log(coarse.delta / fine.delta);
}
}  // namespace

// A quadratic has no continuum error: what remains at fixed k_h is the lattice sum's, the same
// relative error at every Δ (the operator is scale-free on a lattice).
TEST(Laplacian, OnALatticeAtFixedKhTheErrorStallsAtTheDiscreteFloor) {
  const double floor = error(TestField::quadratic, 20, 1.5 / 20).l2;
  EXPECT_GT(floor, 1e-4);
  for (int cells : {40, 80}) EXPECT_NEAR(error(TestField::quadratic, cells, 1.5 / cells).l2, floor, 1e-10 * floor);
  // The smooth periodic field falls towards the same floor: orders decay below 1 …
  const LaplacianError e40 = error(TestField::sine, 40, 1.5 / 40), e80 = error(TestField::sine, 80, 1.5 / 80),
                       e160 = error(TestField::sine, 160, 1.5 / 160);
  EXPECT_LT(order(e80, e160), 0.8);
  EXPECT_LT(order(e80, e160), order(e40, e80));
  // … and the distance to the floor shrinks as h² (the continuum part).
  EXPECT_NEAR(std::log((e80.l2 - floor) / (e160.l2 - floor)) / std::log(2.0), 2.0, 0.4);
}

TEST(Laplacian, AtFixedHTheErrorFallsToTheContinuumFloorOfOrderTwo) {
  double floors[3];
  const double hs[3] = {0.16, 0.08, 0.04};
  for (int k = 0; k < 3; ++k) {
    const double h = hs[k];
    const LaplacianError coarse = error(TestField::sine, int(std::lround(3.2 / h)), h),
                         fine = error(TestField::sine, int(std::lround(6.4 / h)), h);
    // k_h 3.2 → 6.4 changes it < 3 %: the lattice part left at k_h = 3.2 (about 2e-4) against a
    // floor of 9e-3 at the smallest h.
    EXPECT_LT(std::abs(fine.l2 / coarse.l2 - 1.0), 0.03) << h;
    floors[k] = fine.l2;
  }
  EXPECT_NEAR(std::log(floors[0] / floors[1]) / std::log(2.0), 2.0, 0.15);
  EXPECT_NEAR(std::log(floors[1] / floors[2]) / std::log(2.0), 2.0, 0.1);
}

TEST(Laplacian, OnADisorderedSetAtFixedKhTheErrorGrowsAsDeltaShrinks) {
  for (double disorder : {0.05, 0.2}) {
    const LaplacianError e40 = error(TestField::sine, 40, 1.5 / 40, disorder), e160 = error(TestField::sine, 160, 1.5 / 160, disorder);
    EXPECT_NEAR(order(e40, e160), -1.0, 0.1) << disorder;  // the first-derivative term ∝ disorder/h
  }
  // Seeded: the same seed gives the same particles, another seed other ones.
  EXPECT_EQ(error(TestField::sine, 40, 1.5 / 40, 0.2, 3).l2, error(TestField::sine, 40, 1.5 / 40, 0.2, 3).l2);
  EXPECT_NE(error(TestField::sine, 40, 1.5 / 40, 0.2, 3).l2, error(TestField::sine, 40, 1.5 / 40, 0.2, 4).l2);
}

// At a free surface the kernel is truncated: Σ V_j (f_i − f_j)… keeps the one-sided first
// derivative term, |∇f|/h, so the error grows as 1/Δ at fixed k_h.
TEST(Laplacian, AtAFreeSurfaceTheTruncatedKernelErrorGrowsAsOneOverDelta) {
  const LaplacianError e20 = error(TestField::quadratic_surface, 20, 1.5 / 20),
                       e80 = error(TestField::quadratic_surface, 80, 1.5 / 80);
  EXPECT_GT(e20.l2, 1.0);
  EXPECT_NEAR(order(e20, e80), -1.0, 0.1);
}
