#include "crushband/verification/kernel_moments.hpp"

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <functional>
#include <numbers>

#include "crushband/sph/kernel.hpp"

namespace crushband::verification {

namespace {

using boost::math::quadrature::gauss_kronrod;

// Adaptive G10–K21 to 1e-14 relative; its error estimate is kept. The rule stops on a relative
// error, so every integrand handed to it must be sign-definite (no cancellation to round-off):
// the callers split the support into pieces where each x_k has one sign.
double adaptive(const std::function<double(double)>& f, double a, double b, double& error) {
  double e = 0.0;
  const double v = gauss_kronrod<double, 21>::integrate(f, a, b, 12, 1e-14, &e);
  error = std::max(error, e);
  return v;
}

// ∫ g(x) W(|x|) dV over the support |x| ≤ 2 (h = 1), nested so that the limits follow the
// support: x₁ then x₂ in 2D; x₁, then the radius ρ and angle φ about the x₁ axis in 3D (the φ
// integrand is a trigonometric polynomial of low degree, which the 21-point Kronrod rule on a
// quadrant integrates exactly). Split at x₁ = 0 and by the sign of x₂ (2D) or the quadrant of φ.
template <int dim>
double moment(const std::function<double(double, double, double)>& g, double& error) {
  const sph::WendlandC2<dim> w(1.0);
  constexpr double quarter = 0.5 * std::numbers::pi;
  double total = 0.0;
  for (int piece = 0; piece < (dim == 2 ? 2 : 4); ++piece) {
    auto inner = [&](double x1) {
      const double r1 = std::sqrt(std::max(0.0, 4.0 - x1 * x1));
      if constexpr (dim == 2) {
        auto f = [&](double x2) { return g(x1, x2, 0.0) * w.value(std::hypot(x1, x2)); };
        return piece == 0 ? adaptive(f, 0.0, r1, error) : adaptive(f, -r1, 0.0, error);
      }
      auto ring = [&](double rho) {
        auto around = [&](double phi) { return g(x1, rho * std::cos(phi), rho * std::sin(phi)); };
        return rho * w.value(std::hypot(x1, rho)) *
               gauss_kronrod<double, 21>::integrate(around, piece * quarter, (piece + 1) * quarter, 0, 0.0, nullptr);
      };
      return adaptive(ring, 0.0, r1, error);
    };
    total += adaptive(inner, -2.0, 0.0, error) + adaptive(inner, 0.0, 2.0, error);
  }
  return total;
}

template <int dim>
ContinuousMoments moments() {
  ContinuousMoments m;
  m.dim = dim;
  double& e = m.error_estimate;
  m.zeroth = moment<dim>([](double, double, double) { return 1.0; }, e);
  m.first = moment<dim>([](double x, double, double) { return x; }, e);
  m.mixed = moment<dim>([](double x, double y, double) { return x * y; }, e);
  m.third = moment<dim>([](double x, double, double) { return x * x * x; }, e);
  m.second = 0.5 * moment<dim>([](double x, double, double) { return x * x; }, e);
  m.fourth = moment<dim>([](double x, double, double) { return x * x * x * x; }, e) / 24.0;
  return m;
}

template <int dim>
LatticeMoments lattice(double kh) {
  const sph::WendlandC2<dim> w(kh);
  using Vector = typename sph::WendlandC2<dim>::Vector;
  LatticeMoments m;
  m.dim = dim;
  m.kh = kh;
  const int n = int(std::ceil(2.0 * kh));
  Vector gradient = Vector::Zero();
  const int nz = dim == 3 ? n : 0;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -nz; k <= nz; ++k) {
        Vector x;
        if constexpr (dim == 2) x << i, j;
        else x << i, j, k;
        const double r = x.norm();
        m.sum += w.value(r);
        m.second += 0.5 * x(0) * x(0) * w.value(r);
        gradient += w.gradient(x);
        if (r > 0.0 && (i + j + k) % 2 != 0) m.checkerboard_eigenvalue += 2.0 * 2.0 * w.derivative(r) / r;
      }
  m.second /= kh * kh;
  m.gradient_sum = gradient.norm();
  return m;
}

}  // namespace

ContinuousMoments continuous_moments(int dim) { return dim == 2 ? moments<2>() : moments<3>(); }

double exact_second_moment(int dim) { return dim == 2 ? 5.0 / 36.0 : 2.0 / 15.0; }
double exact_fourth_moment(int dim) { return dim == 2 ? 7.0 / 792.0 : 4.0 / 495.0; }

LatticeMoments lattice_moments(int dim, double kh) { return dim == 2 ? lattice<2>(kh) : lattice<3>(kh); }

}  // namespace crushband::verification
