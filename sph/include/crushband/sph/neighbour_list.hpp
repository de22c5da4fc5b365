#pragma once
// Verlet neighbour list in compressed rows, found through the cell-linked list with radius
// 2h + skin. Every SPH operator loops over it; it is rebuilt only when a particle has moved more
// than half the skin since the last build (docs/model.md §3), and rebuilding reuses its storage.
// W_ij and ∇_iW_ij are evaluated once per step for every pair and shared by all operators.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "crushband/sph/neighbour_search.hpp"

namespace crushband::sph {

template <int dim>
using Positions = Eigen::Matrix<double, dim, Eigen::Dynamic>;

template <int dim>
class NeighbourList {
 public:
  void build(const Positions<dim>& x, double radius) {
    cells_.build(x, radius);
    const int n = int(x.cols());
    start_.resize(std::size_t(n) + 1);
    index_.clear();
    for (int i = 0; i < n; ++i) {
      start_[std::size_t(i)] = index_.size();
      cells_.for_each_neighbour(x, i, [&](int j) { index_.push_back(j); });
    }
    start_[std::size_t(n)] = index_.size();
    built_at_ = x;
  }

  // W_ij and ∇_iW_ij of every pair at the current positions (zero beyond the support).
  template <class Kernel>
  void evaluate_kernel(const Positions<dim>& x, const Kernel& kernel) {
    value_.resize(index_.size());
    gradient_.resize(dim, Eigen::Index(index_.size()));
    const int n = int(start_.size()) - 1;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i)
      for (std::size_t k = start_[std::size_t(i)]; k < start_[std::size_t(i) + 1]; ++k) {
        Eigen::Matrix<double, dim, 1> g;
        value_[k] = kernel.value_and_gradient(x.col(i) - x.col(index_[k]), g);
        gradient_.col(Eigen::Index(k)) = g;
      }
  }

  // fn(j, W_ij, ∇_iW_ij) for every neighbour j of i, after evaluate_kernel.
  template <class Fn>
  void for_each_pair(int i, Fn&& fn) const {
    for (std::size_t k = start_[std::size_t(i)]; k < start_[std::size_t(i) + 1]; ++k)
      fn(index_[k], value_[k], gradient_.col(Eigen::Index(k)));
  }

  // fn(j) for every j ≠ i within the radius at the last build.
  template <class Fn>
  void for_each_neighbour(int i, Fn&& fn) const {
    for (std::size_t k = start_[std::size_t(i)]; k < start_[std::size_t(i) + 1]; ++k) fn(index_[k]);
  }

  double radius() const { return cells_.radius(); }
  std::size_t pairs() const { return index_.size(); }
  // The positions of the last build (a checkpoint restores the list from them).
  const Positions<dim>& built_at() const { return built_at_; }
  // Largest displacement since the last build.
  double max_displacement(const Positions<dim>& x) const {
    double d2 = 0.0;
    for (Eigen::Index i = 0; i < x.cols(); ++i) d2 = std::max(d2, (x.col(i) - built_at_.col(i)).squaredNorm());
    return std::sqrt(d2);
  }

 private:
  CellList<dim> cells_;
  std::vector<std::size_t> start_;
  std::vector<int> index_;
  std::vector<double> value_;
  Positions<dim> gradient_;
  Positions<dim> built_at_;
};

}  // namespace crushband::sph
