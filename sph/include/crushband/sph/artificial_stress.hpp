#pragma once
// The artificial stress of Monaghan (2000) and Gray, Monaghan & Swift (2001) §3 against the
// tensile instability (docs/model.md §3, sph.artificial_stress = ε; off at ε = 0).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace crushband::sph {

// R = −ε Σ_a max(λ_a, 0) e_a e_aᵀ for A = (σ − σ_c1)/ρ² = Σ_a λ_a e_a e_aᵀ: in the principal frame
// R^a = −ε σ^a/ρ² for a tensile σ^a and 0 for a compressive one, rotated back.
inline Eigen::Matrix2d artificial_stress(const Eigen::Matrix2d& A, double epsilon) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> principal;
  principal.computeDirect(A);
  const Eigen::Matrix2d& e = principal.eigenvectors();
  return -epsilon * e * principal.eigenvalues().cwiseMax(0.0).asDiagonal() * e.transpose();
}

// One pair of the artificial stress term in a_i: m_j f_ij⁴ (R_i + R_j)·∇_iW_ij with f_ij = W_ij/W(Δp)
// (n = 4 of Monaghan 2000), so that it acts at the particle spacing and fades beyond it.
inline Eigen::Vector2d artificial_stress_pair(double mj, const Eigen::Matrix2d& Ri, const Eigen::Matrix2d& Rj,
                                              double f, const Eigen::Vector2d& g) {
  const double f2 = f * f;
  return (mj * f2 * f2) * ((Ri + Rj) * g);
}

}  // namespace crushband::sph
