#pragma once
// Moments of the Wendland C2 kernel (docs/model.md §3, Eq. 40): continuous ones by adaptive
// Gauss–Kronrod quadrature in Cartesian coordinates, and the discrete lattice sums an SPH
// particle set actually evaluates.
#include <vector>

namespace crushband::verification {

// With h = 1: A0 = ∫W dV, the odd moments ∫x₁W, ∫x₁x₂W, ∫x₁³W, A2 = ½∫x₁²W dV and
// A4 = (1/24)∫x₁⁴W dV (the Taylor coefficients of the kernel average, Eq. 38).
struct ContinuousMoments {
  int dim = 2;
  double zeroth = 0.0, first = 0.0, mixed = 0.0, third = 0.0, second = 0.0, fourth = 0.0;
  double error_estimate = 0.0;  // the largest of the quadrature's own error estimates
};
ContinuousMoments continuous_moments(int dim);

// Exact values (integrals of the kernel's polynomial in R): A0 = 1, A2 = 5/36 (2D), 2/15 (3D),
// A4 = 7/792 (2D), 4/495 (3D), in units of h^k.
double exact_second_moment(int dim);
double exact_fourth_moment(int dim);

// On the square (2D) or cubic (3D) lattice of spacing Δ = 1 with V_j = Δ^dim and h = k_h Δ,
// about a lattice point i (self term included): Σ_j W_ij V_j, ½Σ_j x_ij,1² W_ij V_j / h² (to
// compare with A2/h²), |Σ_j V_j ∇W_ij| (zero by symmetry) and the Morris operator's eigenvalue
// for the checkerboard mode (−1)^(i₁+i₂+…), 2Σ_j V_j (1 − (−1)^…) x_ij·∇W_ij/|x_ij|², times Δ².
struct LatticeMoments {
  int dim = 2;
  double kh = 1.5;
  double sum = 0.0, second = 0.0, gradient_sum = 0.0, checkerboard_eigenvalue = 0.0;
};
LatticeMoments lattice_moments(int dim, double kh);

}  // namespace crushband::verification
