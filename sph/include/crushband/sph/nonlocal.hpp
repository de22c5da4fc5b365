#pragma once
// Nonlocal equivalent strain over domain particles (docs/model.md §3): the integral form (Eq. 31,
// normalised or raw) and the Morris Laplacian behind the gradient form (Eq. 33), from the kernel
// values the neighbour list holds for this step. Both sum over
// the domain particles only, which imposes the homogeneous Neumann condition at free surfaces.
#include <Eigen/Core>
#include <span>

#include "crushband/sph/kernel.hpp"
#include "crushband/sph/neighbour_list.hpp"

namespace crushband::sph {

// ε̄_i = Σ_j f_j W_ij V_j (/ Σ_j W_ij V_j when normalised), j over the first `domain` particles,
// self term included. Positions of domain particles come first.
template <int dim>
void integral_average(const WendlandC2<dim>& w, const NeighbourList<dim>& neighbours, int domain,
                      std::span<const double> volume, std::span<const double> field, bool normalise,
                      std::span<double> out) {
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    const double self = w.value(0.0) * volume[i];
    double sum = self * field[i], weight = self;
    neighbours.for_each_pair(i, [&](int j, double wij, const auto&) {
      if (j >= domain) return;
      const double wv = wij * volume[j];
      sum += wv * field[j];
      weight += wv;
    });
    out[i] = normalise ? sum / weight : sum;
  }
}

// Morris: ∇²f_i ≈ 2 Σ_j V_j (f_i − f_j) x_ij·∇_iW_ij / |x_ij|², j over domain particles.
template <int dim>
void morris_laplacian(const NeighbourList<dim>& neighbours, const Positions<dim>& x, int domain,
                      std::span<const double> volume, std::span<const double> field, std::span<double> out) {
#pragma omp parallel for schedule(static)
  for (int i = 0; i < domain; ++i) {
    double sum = 0.0;
    neighbours.for_each_pair(i, [&](int j, double, const auto& g) {
      if (j >= domain) return;
      const auto xij = (x.col(i) - x.col(j)).eval();
      sum += volume[j] * (field[i] - field[j]) * xij.dot(g) / xij.squaredNorm();
    });
    out[i] = 2.0 * sum;
  }
}

}  // namespace crushband::sph
