// Kernel moments (docs/model.md §3, Eq. 40): adaptive quadrature against the exact polynomial
// integrals, lattice sums against an independent evaluation, and their continuum limits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "crushband/verification/kernel_moments.hpp"

using namespace crushband::verification;

TEST(KernelMoments, ContinuousMomentsMatchTheExactIntegrals) {
  for (int dim : {2, 3}) {
    const ContinuousMoments m = continuous_moments(dim);
    EXPECT_NEAR(m.zeroth, 1.0, 1e-12) << dim;
    EXPECT_NEAR(m.first, 0.0, 1e-12) << dim;
    EXPECT_NEAR(m.mixed, 0.0, 1e-12) << dim;
    EXPECT_NEAR(m.third, 0.0, 1e-12) << dim;
    EXPECT_NEAR(m.second, dim == 2 ? 5.0 / 36.0 : 2.0 / 15.0, 1e-12) << dim;
    EXPECT_NEAR(m.fourth, dim == 2 ? 7.0 / 792.0 : 4.0 / 495.0, 1e-12) << dim;
    EXPECT_LT(m.error_estimate, 1e-12);
  }
}

// Σ_j W(|x_j|) on the lattice, from the kernel's formula written out here (not the solver's class).
double lattice_sum_by_hand(int dim, double kh, int power) {
  const double phi = dim == 2 ? 7.0 / (4.0 * std::numbers::pi * kh * kh) : 21.0 / (16.0 * std::numbers::pi * kh * kh * kh);
  double sum = 0.0;
  const int n = 6, nz = dim == 3 ? n : 0;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -nz; k <= nz; ++k) {
        const double R = std::sqrt(double(i * i + j * j + k * k)) / kh;
        if (R < 2.0) sum += std::pow(double(i), power) * phi * std::pow(1.0 - R / 2.0, 4) * (2.0 * R + 1.0);
      }
  return sum;
}

TEST(KernelMoments, LatticeSumsMatchAnIndependentEvaluation) {
  for (int dim : {2, 3})
    for (double kh : {1.2, 1.3, 1.5, 2.0, 2.5}) {
      const LatticeMoments m = lattice_moments(dim, kh);
      EXPECT_NEAR(m.sum, lattice_sum_by_hand(dim, kh, 0), 1e-12) << dim << " " << kh;
      EXPECT_NEAR(m.second, 0.5 * lattice_sum_by_hand(dim, kh, 2) / (kh * kh), 1e-12) << dim << " " << kh;
      EXPECT_LT(m.gradient_sum, 1e-14);  // Σ V ∇W vanishes on a symmetric lattice
    }
}

// As k_h grows the lattice sums approach the continuous moments, and the checkerboard eigenvalue
// its continuum value: half the neighbours carry 1 − (−1) = 2, so λΔ² → 2·2π∫W'(r) dr/2 = −7/k_h².
TEST(KernelMoments, LatticeSumsApproachTheContinuumAsKhGrows) {
  for (int dim : {2, 3}) {
    double previous = INFINITY;
    for (double kh : {1.2, 1.5, 2.0, 2.5}) {
      const LatticeMoments m = lattice_moments(dim, kh);
      EXPECT_LT(std::abs(m.sum - 1.0), previous) << dim << " " << kh;
      previous = std::abs(m.sum - 1.0);
    }
    EXPECT_LT(previous, 5e-4);
    EXPECT_LT(std::abs(lattice_moments(dim, 2.5).second / (dim == 2 ? 5.0 / 36.0 : 2.0 / 15.0) - 1.0), 2e-4);
  }
  const LatticeMoments coarse = lattice_moments(2, 1.5), fine = lattice_moments(2, 2.5);
  EXPECT_NEAR(coarse.checkerboard_eigenvalue, -2.9, 0.01);  // the value the stability issue quotes
  const double continuum = -7.0 / (2.5 * 2.5);
  EXPECT_NEAR(fine.checkerboard_eigenvalue / continuum, 1.0, 0.02);
  EXPECT_LT(std::abs(fine.checkerboard_eigenvalue / continuum - 1.0),
            std::abs(coarse.checkerboard_eigenvalue / (-7.0 / 2.25) - 1.0));
}
