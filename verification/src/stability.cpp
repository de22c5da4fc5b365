#include "crushband/verification/stability.hpp"

#include <cmath>
#include <sstream>

#include "crushband/sph/kernel.hpp"
#include "crushband/sph/neighbour_list.hpp"
#include "crushband/sph/nonlocal.hpp"
#include "crushband/sph/solver.hpp"

namespace crushband::verification {

std::vector<CheckerboardFactor> checkerboard_factors(double kh, std::span<const double> l_over_delta, int cells) {
  const double delta = 1.0, h = kh * delta;
  const int n = cells * cells;
  sph::Positions<2> x(2, n);
  const auto count = static_cast<std::size_t>(n);
  std::vector<double> mode(count), volume(count, delta * delta), lap(count);
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      x.col(i * cells + j) << i * delta, j * delta;
      mode[std::size_t(i * cells + j)] = (i + j) % 2 == 0 ? 1.0 : -1.0;
    }
  const sph::WendlandC2<2> w(h);
  sph::NeighbourList<2> neighbours;
  neighbours.build(x, w.support());
  neighbours.evaluate_kernel(x, w);
  sph::morris_laplacian<2>(neighbours, x, n, volume, mode, lap);
  const double far = 2.0 * h, last = (cells - 1) * delta;
  std::vector<CheckerboardFactor> out;
  for (double l : l_over_delta) {
    CheckerboardFactor f{l, 0.0, 1.0};
    for (int k = 0; k < n; ++k) {
      const double edge = std::min({x(0, k), x(1, k), last - x(0, k), last - x(1, k)});
      const double factor = 1.0 + l * l * lap[std::size_t(k)] / mode[std::size_t(k)];
      if (edge >= far) f.interior = factor;  // the same at every interior particle of the lattice
      if (edge == 0.0) f.edge = std::min(f.edge, factor);
    }
    out.push_back(f);
  }
  return out;
}

namespace {
// RMS of f_i minus the mean of its four nearest lattice neighbours, over particles that have all four.
double roughness(const sph::Particles& p, const std::vector<double>& f, double delta) {
  const int domain = int(p.domain);
  sph::NeighbourList<2> near;
  const sph::Positions<2> x = p.x.leftCols(domain);
  near.build(x, 1.1 * delta);
  double sum = 0.0;
  long count = 0;
  for (int i = 0; i < domain; ++i) {
    double mean = 0.0;
    int k = 0;
    near.for_each_neighbour(i, [&](int j) { mean += f[std::size_t(j)], ++k; });
    if (k != 4) continue;
    const double d = f[std::size_t(i)] - mean / 4.0;
    sum += d * d;
    ++count;
  }
  return count ? std::sqrt(sum / double(count)) : 0.0;
}
}  // namespace

NoiseAmplification gradient_noise_in_run(const scene::Scene& scene, long steps) {
  sph::Solver solver(scene);
  for (long s = 0; s < steps; ++s) solver.step();
  const sph::Particles& p = solver.particles();
  const double delta = scene.sph->spacing;
  NoiseAmplification a;
  const double l2 = scene::gradient_length_squared(scene.model.damage, delta, scene.sph->kh * delta);
  a.l_over_delta = std::sqrt(l2) / delta;
  const double ratio[] = {a.l_over_delta};
  a.predicted = std::abs(checkerboard_factors(scene.sph->kh, ratio, 24).front().interior);
  a.roughness_ratio = roughness(p, p.nonlocal_strain, delta) / roughness(p, p.equivalent_strain, delta);
  a.solver_factor = solver.gradient_checkerboard_factor();
  return a;
}

CourantTrial courant_trial(const scene::Scene& base, double courant, long steps) {
  scene::Scene s = base;
  s.model.damage.model = scene::NonlocalModel::none;
  s.model.options.damage = false;
  s.model.options.plasticity = false;
  s.sph->courant = courant;
  CourantTrial t;
  t.courant = courant;
  try {
    sph::Solver solver(s);
    const sph::Particles& p = solver.particles();
    for (; t.steps < steps; ++t.steps) {
      solver.step();
      double fastest = 0.0;
      for (long i = 0; i < p.domain; ++i) fastest = std::max(fastest, p.v.col(i).norm());
      t.max_speed_over_wave_speed = fastest / solver.wave_speed();
      if (t.max_speed_over_wave_speed > 0.01) {
        std::ostringstream m;
        m << "step " << solver.step_count() << ": a particle moves at " << t.max_speed_over_wave_speed
          << " of the wave speed";
        t.stable = false;
        t.diagnostic = m.str();
        break;
      }
    }
  } catch (const sph::Instability& e) {
    t.stable = false;
    t.diagnostic = e.what();
  }
  return t;
}

}  // namespace crushband::verification
