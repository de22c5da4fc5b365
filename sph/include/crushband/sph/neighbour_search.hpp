#pragma once
// Cell-linked list (docs/model.md §3): cells of edge ≥ the search radius, particles sorted by cell
// (counting sort, no allocation once the arrays have grown), pairs found in the 3^dim
// surrounding cells. Rebuilt by the caller when a particle has moved more than half the skin.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <vector>

namespace crushband::sph {

template <int dim>
class CellList {
 public:
  using Vector = Eigen::Matrix<double, dim, 1>;

  // positions: one column per particle.
  void build(const Eigen::Matrix<double, dim, Eigen::Dynamic>& positions, double radius) {
    radius_ = radius;
    const Eigen::Index n = positions.cols();
    lower_ = positions.rowwise().minCoeff();
    const Vector upper = positions.rowwise().maxCoeff();
    std::size_t cells = 1;
    for (int d = 0; d < dim; ++d) {
      counts_[d] = std::max<long>(1, long(std::floor((upper(d) - lower_(d)) / radius)) + 1);
      cells *= std::size_t(counts_[d]);
    }
    cell_start_.assign(cells + 1, 0);
    cell_of_.resize(std::size_t(n));
    sorted_.resize(std::size_t(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      cell_of_[std::size_t(i)] = cell_index(positions.col(i));
      ++cell_start_[cell_of_[std::size_t(i)] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (Eigen::Index i = 0; i < n; ++i) sorted_[fill_[cell_of_[std::size_t(i)]]++] = int(i);
  }

  double radius() const { return radius_; }

  // Calls fn(j) for every particle j ≠ i (any order) with |x_i − x_j| < radius.
  template <class Fn>
  void for_each_neighbour(const Eigen::Matrix<double, dim, Eigen::Dynamic>& positions, int i, Fn&& fn) const {
    const Vector xi = positions.col(i);
    std::array<long, dim> c = coordinates(xi);
    const double r2 = radius_ * radius_;
    visit_block(c, [&](std::size_t cell) {
      for (std::size_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const int j = sorted_[k];
        if (j != i && (positions.col(j) - xi).squaredNorm() < r2) fn(j);
      }
    });
  }

 private:
  std::array<long, dim> coordinates(const Vector& x) const {
    std::array<long, dim> c;
    for (int d = 0; d < dim; ++d)
      c[d] = std::clamp(long(std::floor((x(d) - lower_(d)) / radius_)), 0L, counts_[d] - 1);
    return c;
  }
  std::size_t linear(const std::array<long, dim>& c) const {
    std::size_t index = 0;
    for (int d = dim - 1; d >= 0; --d) index = index * std::size_t(counts_[d]) + std::size_t(c[d]);
    return index;
  }
  std::size_t cell_index(const Vector& x) const { return linear(coordinates(x)); }

  // The 3^dim cells around c that exist.
  template <class Fn>
  void visit_block(const std::array<long, dim>& c, Fn&& fn) const {
    constexpr int block = dim == 2 ? 9 : 27;
    for (int k = 0; k < block; ++k) {
      std::array<long, dim> o;
      bool inside = true;
      for (int d = 0, code = k; d < dim; ++d, code /= 3) {
        o[d] = c[d] + code % 3 - 1;
        inside = inside && o[d] >= 0 && o[d] < counts_[d];
      }
      if (inside) fn(linear(o));
    }
  }

  double radius_ = 0.0;
  Vector lower_ = Vector::Zero();
  std::array<long, dim> counts_{};
  std::vector<std::size_t> cell_start_, fill_, cell_of_;
  std::vector<int> sorted_;
};

}  // namespace crushband::sph
