// Wendland C2 kernel (docs/model.md §3): continuous normalisation, odd moments and A2 in 2D and 3D
// by Gauss–Legendre quadrature (exact for these polynomials), and the gradient against central
// differences.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <boost/math/quadrature/gauss.hpp>
#include <numbers>
#include <random>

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

namespace {
// ∫f dV over the support |x| < 2h by a product Gauss–Legendre rule in polar (2D) or spherical
// (3D) coordinates: 10 points in r (exact for the kernel's polynomial times r^k, k ≤ 14), 16 in
// cos φ and 24 in θ over [0, 2π), the whole rule turned by `turn`. The θ nodes are not spaced by
// π, so the node set has no point symmetry: Σ x·W vanishes only if W depends on |x| alone, as
// then ∫x W dV = ∫r^dim W dr · ∫n dΩ, and the angular rule integrates n and n⊗n to rounding (its
// error for 24 nodes on cos θ is below 1e-30).
template <int dim, class F>
double support_integral(F&& f, double h, const Eigen::Matrix<double, dim, dim>& turn) {
  using Vector = Eigen::Matrix<double, dim, 1>;
  const double two_pi = 2.0 * std::numbers::pi;
  auto along = [&](const Vector& direction) {
    return radial([&](double r) { return std::pow(r, dim - 1) * f(Vector(r * (turn * direction))); }, h);
  };
  if constexpr (dim == 2)
    return gauss<double, 24>::integrate([&](double t) { return along(Vector(std::cos(t), std::sin(t))); }, 0.0, two_pi);
  else
    return gauss<double, 16>::integrate(
        [&](double mu) {
          const double s = std::sqrt(1.0 - mu * mu);
          return gauss<double, 24>::integrate(
              [&](double t) { return along(Vector(s * std::cos(t), s * std::sin(t), mu)); }, 0.0, two_pi);
        },
        -1.0, 1.0);
}

// A random rotation (fixed seed): the normalised quaternion of four normal deviates.
template <int dim>
Eigen::Matrix<double, dim, dim> random_turn(std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  if constexpr (dim == 2) {
    return Eigen::Rotation2Dd(std::atan2(normal(random), normal(random))).toRotationMatrix();
  } else {
    Eigen::Quaterniond q(normal(random), normal(random), normal(random), normal(random));
    return q.normalized().toRotationMatrix();
  }
}

// Moments of W and ∇W through value_and_gradient (the vector interface the pair pass uses) on the
// rotated rule: A0 = ∫W = 1, ∫x W = 0, ∫∇W = 0 and ∫x_a ∂_b W = −δ_ab (by parts, W(2h) = 0);
// and, to show that the rule sees odd moments, ∫x₁ W·(1 + ε x₁/h) = 2εA2/h for a non-radial
// weight. Rounding of a few thousand terms of size ≤ 1: 1e-13 (times h for moments with one x).
template <int dim>
void expect_radial_moments(double h, std::uint64_t seed) {
  using Vector = Eigen::Matrix<double, dim, 1>;
  const WendlandC2<dim> w(h);
  std::mt19937_64 random(seed);
  const auto turn = random_turn<dim>(random);
  auto moment = [&](auto&& of_x_w_gradient) {
    return support_integral<dim>(
        [&](const Vector& x) {
          Vector g;
          const double v = w.value_and_gradient(x, g);
          return of_x_w_gradient(x, v, g);
        },
        h, turn);
  };
  EXPECT_NEAR(moment([](const Vector&, double v, const Vector&) { return v; }), 1.0, 1e-13) << dim;
  for (int a = 0; a < dim; ++a) {
    EXPECT_NEAR(moment([&](const Vector& x, double v, const Vector&) { return x(a) * v; }), 0.0, 1e-13 * h) << a;
    EXPECT_NEAR(moment([&](const Vector&, double, const Vector& g) { return g(a); }) * h, 0.0, 1e-13) << a;
    for (int b = 0; b < dim; ++b)
      EXPECT_NEAR(moment([&](const Vector& x, double, const Vector& g) { return x(a) * g(b); }), a == b ? -1.0 : 0.0,
                  1e-13)
          << a << b;
  }
  const double epsilon = 1e-3;
  EXPECT_NEAR(moment([&](const Vector& x, double v, const Vector&) { return x(0) * v * (1.0 + epsilon * x(0) / h); }),
              2.0 * epsilon * w.second_moment() / h, 1e-13 * h);
}
}  // namespace

TEST(Kernel, CompactSupportAndOddMomentsVanish) {
  const WendlandC2<2> w(1.5);
  EXPECT_EQ(w.value(3.0), 0.0);
  EXPECT_EQ(w.value(3.1), 0.0);
  EXPECT_GT(w.value(2.999), 0.0);
  expect_radial_moments<2>(1.5, 11);
  expect_radial_moments<2>(0.75e-3, 12);
  expect_radial_moments<3>(0.8, 13);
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
