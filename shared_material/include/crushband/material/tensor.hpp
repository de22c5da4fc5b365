#pragma once
// Symmetric second- and fourth-order tensors in Mandel notation: a symmetric 3x3 tensor is a
// 6-vector (xx, yy, zz, √2·yz, √2·xz, √2·xy), so double contraction is a dot product and a
// fourth-order tensor with minor symmetries is a 6x6 matrix acting by ordinary products.
#include <Eigen/Dense>

namespace crushband::material {

using Tensor2 = Eigen::Matrix3d;
using Mandel = Eigen::Matrix<double, 6, 1>;
using Tangent = Eigen::Matrix<double, 6, 6>;

Mandel to_mandel(const Tensor2& t);
Tensor2 from_mandel(const Mandel& m);

inline double mean(const Tensor2& t) { return t.trace() / 3.0; }
inline Tensor2 deviator(const Tensor2& t) { return t - mean(t) * Tensor2::Identity(); }
// q = √(3/2)‖s‖ (Eq. 15 context)
inline double von_mises(const Tensor2& t) { return std::sqrt(1.5) * deviator(t).norm(); }

Mandel identity_mandel();               // 1
Tangent volumetric_projector();         // (1/3) 1⊗1
Tangent deviatoric_projector();         // I − (1/3) 1⊗1
Tangent isotropic_elasticity(double bulk, double shear);  // Eq. 13

// C_ijkl from a Mandel 6x6 matrix, for contractions with vectors (acoustic tensor).
double component(const Tangent& c, int i, int j, int k, int l);

}  // namespace crushband::material
