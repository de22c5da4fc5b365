#include "crushband/material/damage.hpp"

#include <cmath>

namespace crushband::material {

double damage(const Parameters& p, double kappa) {  // Eq. 1
  if (kappa <= p.kappa0) return 0.0;
  return 1.0 - (p.kappa0 / kappa) * ((1.0 - p.a) + p.a * std::exp(-p.b * (kappa - p.kappa0)));
}

double damage_slope(const Parameters& p, double kappa) {  // d/dκ of Eq. 1
  if (kappa <= p.kappa0) return 0.0;
  const double e = std::exp(-p.b * (kappa - p.kappa0));
  return p.kappa0 / (kappa * kappa) * ((1.0 - p.a) + p.a * e) + p.kappa0 / kappa * p.a * p.b * e;
}

namespace {
// Eq. 2 written as ε_eq = A·I1 + √(B²·I1² + C·J2)/(2k).
struct DeVree {
  double A, B, C;
  explicit DeVree(const Parameters& p)
      : A((p.k - 1.0) / (2.0 * p.k * (1.0 - 2.0 * p.nu))),
        B((p.k - 1.0) / (1.0 - 2.0 * p.nu)),
        C(2.0 * p.k / ((1.0 + p.nu) * (1.0 + p.nu))) {}
};
// J2 = 3 tr(ε·ε) − (tr ε)² = 3‖dev ε‖², computed from the deviator so that it is ≥ 0 exactly.
double j2(const Tensor2& e) { return 3.0 * deviator(e).squaredNorm(); }
}  // namespace

double equivalent_strain(const Parameters& p, const Tensor2& strain) {  // Eq. 2
  const DeVree c(p);
  const double i1 = strain.trace();
  const double root = std::sqrt(c.B * c.B * i1 * i1 + c.C * j2(strain));
  // Under pure isotropic compression A·I1 = −|B·I1|/(2k): the sum cancels to rounding; clamp.
  return std::max(0.0, c.A * i1 + root / (2.0 * p.k));
}

Tensor2 equivalent_strain_gradient(const Parameters& p, const Tensor2& strain) {
  const DeVree c(p);
  const double i1 = strain.trace();
  const Tensor2 one = Tensor2::Identity();
  const double root = std::sqrt(c.B * c.B * i1 * i1 + c.C * j2(strain));
  if (root == 0.0) return c.A * one;
  // dI1/dε = 1, dJ2/dε = 6 dev ε
  const Tensor2 droot = (c.B * c.B * i1 * one + 3.0 * c.C * deviator(strain)) / root;
  return c.A * one + droot / (2.0 * p.k);
}

double degradation(const Parameters& p, Degradation form, double d) {  // Eq. 8
  const double intact = form == Degradation::quadratic ? (1.0 - d) * (1.0 - d) : (1.0 - d);
  return (1.0 - p.kbar) * intact + p.kbar;
}

double degradation_slope(const Parameters& p, Degradation form, double d) {
  return (1.0 - p.kbar) * (form == Degradation::quadratic ? -2.0 * (1.0 - d) : -1.0);
}

double stiffness_factor(const Parameters& p, Degradation form, double d) {  // Eq. 12
  // 1 − θ(1 − g) written as (1 − θ) + θg: with θ = 1 it is g itself, not 1 − (1 − g), which
  // rounds to 0 once g < 1e-16 while d is still below 1.
  return (1.0 - p.theta) + p.theta * degradation(p, form, d);
}

double stiffness_factor_slope(const Parameters& p, Degradation form, double d) {
  return p.theta * degradation_slope(p, form, d);
}

}  // namespace crushband::material
