#include "crushband/verification/laplacian.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "crushband/sph/kernel.hpp"
#include "crushband/sph/neighbour_list.hpp"
#include "crushband/sph/nonlocal.hpp"

namespace crushband::verification {

std::string to_string(TestField f) {
  switch (f) {
    case TestField::quadratic: return "quadratic";
    case TestField::sine: return "sine";
    case TestField::quadratic_surface: return "quadratic_surface";
  }
  return "";
}

LaplacianError morris_laplacian_error(const LaplacianSetup& c) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double delta = 1.0 / c.cells;
  const bool periodic = c.field == TestField::sine;
  std::mt19937_64 random(c.seed);
  std::uniform_real_distribution<double> jitter(-c.disorder * delta, c.disorder * delta);

  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < c.cells; ++i)
    for (int j = 0; j < c.cells; ++j) {
      Eigen::Vector2d x((i + 0.5) * delta, (j + 0.5) * delta);
      if (c.disorder > 0.0) x += Eigen::Vector2d(jitter(random), jitter(random));
      points.push_back(x);
    }
  const int own = int(points.size());
  // Periodic images within the support complete the kernel of the periodic field.
  if (periodic)
    for (int k = 0; k < own; ++k)
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy) {
          if (sx == 0 && sy == 0) continue;
          const Eigen::Vector2d x = points[std::size_t(k)] + Eigen::Vector2d(sx, sy);
          if (x.x() > -2.0 * c.h && x.x() < 1.0 + 2.0 * c.h && x.y() > -2.0 * c.h && x.y() < 1.0 + 2.0 * c.h)
            points.push_back(x);
        }

  const int n = int(points.size());
  sph::Positions<2> x(2, n);
  const auto count = static_cast<std::size_t>(n);
  std::vector<double> f(count), volume(count, delta * delta), lap(count);
  for (int k = 0; k < n; ++k) {
    x.col(k) = points[std::size_t(k)];
    const double px = x(0, k), py = x(1, k);
    f[std::size_t(k)] = periodic ? std::sin(two_pi * px) * std::sin(two_pi * py) : px * px + py * py;
  }
  const sph::WendlandC2<2> w(c.h);
  sph::NeighbourList<2> neighbours;
  neighbours.build(x, w.support());
  neighbours.evaluate_kernel(x, w);
  sph::morris_laplacian<2>(neighbours, x, n, volume, f, lap);

  LaplacianError e;
  e.delta = delta;
  e.h = c.h;
  double num = 0.0, den = 0.0, max_error = 0.0, max_exact = 0.0;
  for (int k = 0; k < own; ++k) {
    const double px = x(0, k), py = x(1, k);
    const double edge = std::min({px, py, 1.0 - px, 1.0 - py});
    const bool measured = c.field == TestField::sine        ? true
                          : c.field == TestField::quadratic ? edge >= 2.0 * c.h
                                                            : edge < delta;
    if (!measured) continue;
    const double exact = periodic ? -2.0 * two_pi * two_pi * f[std::size_t(k)] : 4.0;
    const double d = lap[std::size_t(k)] - exact;
    num += d * d;
    den += exact * exact;
    max_error = std::max(max_error, std::abs(d));
    max_exact = std::max(max_exact, std::abs(exact));
    ++e.evaluated;
  }
  e.l2 = e.evaluated ? std::sqrt(num / den) : 0.0;
  e.max = e.evaluated ? max_error / max_exact : 0.0;
  return e;
}

}  // namespace crushband::verification
