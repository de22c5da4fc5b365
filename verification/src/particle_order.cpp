#include "crushband/verification/particle_order.hpp"

#include <algorithm>
#include <cmath>

#include "crushband/sph/kernel.hpp"

namespace crushband::verification {

std::vector<KernelSums> kernel_sums(std::span<const double> x, std::span<const double> y,
                                    std::span<const double> volume, double h, std::span<const std::size_t> at) {
  const sph::WendlandC2<2> w(h);
  std::vector<KernelSums> sums;
  sums.reserve(at.size());
  for (const std::size_t i : at) {
    double gx = 0.0, gy = 0.0, shepard = 0.0;
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j], r = std::hypot(dx, dy);
      shepard += volume[j] * w.value(r);
      if (r == 0.0) continue;
      const double dw_over_r = w.derivative(r) / r;  // ∇_iW_ij = W'(r) x_ij/r
      gx += volume[j] * dw_over_r * dx;
      gy += volume[j] * dw_over_r * dy;
    }
    sums.push_back({std::hypot(gx, gy) * h, shepard});
  }
  return sums;
}

OrderSummary summarise(std::span<const KernelSums> sums) {
  OrderSummary s;
  s.particles = sums.size();
  for (const KernelSums& k : sums) {
    const double error = std::abs(1.0 - k.shepard);
    s.mean_gradient += k.gradient;
    s.mean_shepard_error += error;
    s.max_gradient = std::max(s.max_gradient, k.gradient);
    s.max_shepard_error = std::max(s.max_shepard_error, error);
  }
  if (!sums.empty()) s.mean_gradient /= double(sums.size()), s.mean_shepard_error /= double(sums.size());
  return s;
}

}  // namespace crushband::verification
