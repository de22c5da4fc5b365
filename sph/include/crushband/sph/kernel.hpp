#pragma once
// Wendland C2 kernel (Eq. 25) with support radius 2h, in 2D and 3D (docs/model.md §3).
#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace crushband::sph {

template <int dim>
class WendlandC2 {
  static_assert(dim == 2 || dim == 3);

 public:
  using Vector = Eigen::Matrix<double, dim, 1>;

  explicit WendlandC2(double h) : h_(h), inverse_h_(1.0 / h), factor_(normalisation(h)) {}

  double h() const { return h_; }
  double support() const { return 2.0 * h_; }

  // W(r) = φ (1 − R/2)⁴ (2R + 1), R = r/h ≤ 2; φ = 7/(4πh²) in 2D, 21/(16πh³) in 3D.
  double value(double r) const {
    const double R = r / h_;
    if (R >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * R;
    return factor_ * t * t * t * t * (2.0 * R + 1.0);
  }

  // dW/dr = −5φ R (1 − R/2)³ / h.
  double derivative(double r) const {
    const double R = r / h_;
    if (R >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * R;
    return -5.0 * factor_ * R * t * t * t / h_;
  }

  // ∇_i W_ij for x_ij = x_i − x_j: (dW/dr) x_ij / r (zero at r = 0).
  Vector gradient(const Vector& xij) const {
    const double r = xij.norm();
    if (r == 0.0) return Vector::Zero();
    return derivative(r) / r * xij;
  }

  // W and ∇_iW_ij together, from one square root (the per-step pair pass).
  double value_and_gradient(const Vector& xij, Vector& gradient) const {
    const double r = xij.norm(), R = r * inverse_h_;
    if (R >= 2.0 || r == 0.0) {
      gradient.setZero();
      return R >= 2.0 ? 0.0 : factor_;
    }
    const double t = 1.0 - 0.5 * R, t3 = t * t * t;
    gradient = (-5.0 * factor_ * t3 * inverse_h_ * inverse_h_) * xij;  // (dW/dr)/r = −5φ t³/h²
    return factor_ * t3 * t * (2.0 * R + 1.0);
  }

  // A2 = ½∫x₁²W dV: 5h²/36 (2D), 2h²/15 (3D); Eq. 40.
  double second_moment() const { return (dim == 2 ? 5.0 / 36.0 : 2.0 / 15.0) * h_ * h_; }

 private:
  static double normalisation(double h) {
    return dim == 2 ? 7.0 / (4.0 * std::numbers::pi * h * h) : 21.0 / (16.0 * std::numbers::pi * h * h * h);
  }
  double h_, inverse_h_;
  double factor_;
};

}  // namespace crushband::sph
