#include "crushband/material/tensor.hpp"

#include <cmath>

namespace crushband::material {

namespace {
constexpr int row[6] = {0, 1, 2, 1, 0, 0};
constexpr int col[6] = {0, 1, 2, 2, 2, 1};
const double sqrt2 = std::sqrt(2.0);

int mandel_index(int i, int j) {
  if (i == j) return i;
  const int s = i + j;  // (1,2) → 3, (0,2) → 4, (0,1) → 5
  return s == 3 ? 3 : (s == 2 ? 4 : 5);
}
double weight(int m) { return m < 3 ? 1.0 : sqrt2; }
}  // namespace

Mandel to_mandel(const Tensor2& t) {
  Mandel m;
  for (int a = 0; a < 6; ++a) m(a) = weight(a) * 0.5 * (t(row[a], col[a]) + t(col[a], row[a]));
  return m;
}

Tensor2 from_mandel(const Mandel& m) {
  Tensor2 t;
  for (int a = 0; a < 6; ++a) t(row[a], col[a]) = t(col[a], row[a]) = m(a) / weight(a);
  return t;
}

Mandel identity_mandel() {
  Mandel one = Mandel::Zero();
  one.head<3>().setOnes();
  return one;
}

Tangent volumetric_projector() {
  const Mandel one = identity_mandel();
  return one * one.transpose() / 3.0;
}

Tangent deviatoric_projector() { return Tangent::Identity() - volumetric_projector(); }

Tangent isotropic_elasticity(double bulk, double shear) {
  return 3.0 * bulk * volumetric_projector() + 2.0 * shear * deviatoric_projector();
}

double component(const Tangent& c, int i, int j, int k, int l) {
  const int a = mandel_index(i, j), b = mandel_index(k, l);
  return c(a, b) / (weight(a) * weight(b));
}

}  // namespace crushband::material
