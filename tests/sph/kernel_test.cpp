// Wendland C2 kernel (docs/model.md §3): continuous normalisation, odd moments and A2 in 2D and 3D
// by Gauss–Legendre quadrature (exact for these polynomials), and the gradient against central
// differences.
#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss.hpp>
#include <numbers>

#include "crushband/sph/kernel.hpp"

using crushband::sph::WendlandC2;
using boost::math::quadrature::gauss;

namespace {
// ∫_0^{2h} f(r) dr; W is a degree-5 polynomial in r, so 10 points integrate r^k·W exactly (k ≤ 14).
template <class F>
double radial(F&& f, double h) {
  return gauss<double, 10>::integrate(f, 0.0, 2.0 * h);
}
}  // namespace

TEST(Kernel, ContinuousMoments2D) {
  for (double h : {1e-3, 0.75e-3, 1.0, 3.0}) {
    const WendlandC2<2> w(h);
    const double pi = std::numbers::pi;
    // A0 = ∫W dA = 2π∫rW dr; A2 = ½∫x²W dA = ½·π∫r³W dr.
    EXPECT_NEAR(radial([&](double r) { return 2 * pi * r * w.value(r); }, h), 1.0, 1e-14);
    const double a2 = radial([&](double r) { return 0.5 * pi * r * r * r * w.value(r); }, h);
    EXPECT_NEAR(a2 / (h * h), 5.0 / 36.0, 1e-14);
    EXPECT_NEAR(w.second_moment(), a2, 1e-14 * h * h);
  }
}

TEST(Kernel, ContinuousMoments3D) {
  for (double h : {1e-3, 1.0, 2.5}) {
    const WendlandC2<3> w(h);
    const double pi = std::numbers::pi;
    // A0 = 4π∫r²W dr; A2 = ½∫x²W dV = ½·(4π/3)∫r⁴W dr.
    EXPECT_NEAR(radial([&](double r) { return 4 * pi * r * r * w.value(r); }, h), 1.0, 1e-14);
    const double a2 = radial([&](double r) { return 0.5 * 4 * pi / 3 * std::pow(r, 4) * w.value(r); }, h);
    EXPECT_NEAR(a2 / (h * h), 2.0 / 15.0, 1e-14);
    EXPECT_NEAR(w.second_moment(), a2, 1e-14 * h * h);
  }
}

TEST(Kernel, CompactSupportAndOddMomentsVanish) {
  const WendlandC2<2> w(1.5);
  EXPECT_EQ(w.value(3.0), 0.0);
  EXPECT_EQ(w.value(3.1), 0.0);
  EXPECT_GT(w.value(2.999), 0.0);
  // ∫x₁W dA over the disc: the integrand is odd in x₁, so a symmetric rule gives 0 to rounding.
  double first = 0.0;
  const int n = 400;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -3.0 + 6.0 * (i + 0.5) / n, y = -3.0 + 6.0 * (j + 0.5) / n;
      first += x * w.value(std::hypot(x, y)) * (6.0 / n) * (6.0 / n);
    }
  EXPECT_NEAR(first, 0.0, 1e-14);
}

TEST(Kernel, GradientMatchesCentralDifferences) {
  const WendlandC2<3> w(0.8);
  const Eigen::Vector3d points[] = {{0.3, -0.2, 0.1}, {1.0, 0.5, -0.7}, {-0.05, 0.02, 0.01}, {1.2, 0.9, 0.0}};
  for (const auto& x : points) {
    const Eigen::Vector3d g = w.gradient(x);
    for (int d = 0; d < 3; ++d) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e(d) = 1e-6;
      const double fd = (w.value((x + e).norm()) - w.value((x - e).norm())) / 2e-6;
      EXPECT_NEAR(g(d), fd, 1e-7 * g.norm()) << d;
    }
  }
  EXPECT_EQ(w.gradient(Eigen::Vector3d::Zero()).norm(), 0.0);
}

// The per-step pair pass uses value_and_gradient; it must be the same kernel, and exactly odd in
// x_ij (momentum conservation relies on ∇_jW_ji = −∇_iW_ij to the bit).
TEST(Kernel, FusedValueAndGradientAgreeAndAreExactlyOdd) {
  const WendlandC2<2> w(0.75e-3);
  for (double r : {0.0, 1e-5, 3e-4, 0.75e-3, 1.2e-3, 1.4999e-3, 1.5e-3, 2e-3}) {
    const Eigen::Vector2d x(r * 0.6, -r * 0.8);
    Eigen::Vector2d g, g_minus;
    const double v = w.value_and_gradient(x, g);
    w.value_and_gradient(-x, g_minus);
    EXPECT_NEAR(v, w.value(x.norm()), 1e-13 * w.value(0.0)) << r;
    EXPECT_NEAR((g - w.gradient(x)).norm(), 0.0, 1e-12 * std::max(1.0, w.gradient(x).norm())) << r;
    EXPECT_EQ(g_minus, -g) << r;
  }
}
