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

  // W_ij and ∇_iW_ij of every pair at the current positions. A pair beyond the support (a fifth of
  // the list, inside the skin) would add exact zeros to every sum, so each row keeps only the pairs
  // with |x_ij| < 2h, packed at the front of its slot (the operators' sums are unchanged).
  template <class Kernel>
  void evaluate_kernel(const Positions<dim>& x, const Kernel& kernel) {
    pairs_.resize(index_.size());
    const int n = int(start_.size()) - 1;
    end_.resize(std::size_t(n));
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) end_[std::size_t(i)] = evaluate_row(x, kernel, i);
  }

  // fn(j, W_ij, ∇_iW_ij) for every neighbour j of i inside the support, after evaluate_kernel.
  template <class Fn>
  void for_each_pair(int i, Fn&& fn) const {
    for (std::size_t k = start_[std::size_t(i)]; k < end_[std::size_t(i)]; ++k) {
      const Pair& pair = pairs_[k];
      fn(pair.j, pair.value, pair.gradient);
    }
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
  // Row i's pairs inside the support, packed from start_[i]; returns the row's end. Locals, so
  // that the stores into pairs_ need not reload anything.
  // Row i's pairs inside the support, packed from start_[i]; returns the row's end. The kernel and
  // the arrays are held in locals so that the stores into pairs_ need not reload them.
  template <class Kernel>
  std::size_t evaluate_row(const Positions<dim>& x, const Kernel& kernel, int i) {
    const Kernel w = kernel;
    const double support2 = w.support() * w.support();
    const Eigen::Matrix<double, dim, 1> xi = x.col(i);
    const int* index = index_.data();
    Pair* pairs = pairs_.data();
    std::size_t end = start_[std::size_t(i)];
    for (std::size_t k = end, last = start_[std::size_t(i) + 1]; k < last; ++k) {
      const int j = index[k];
      const Eigen::Matrix<double, dim, 1> xij = xi - x.col(j);
      if (xij.squaredNorm() >= support2) continue;
      Eigen::Matrix<double, dim, 1> g;
      const double value = w.value_and_gradient(xij, g);
      pairs[end++] = {g, value, j};
    }
    return end;
  }

  CellList<dim> cells_;
  std::vector<std::size_t> start_;
  std::vector<int> index_;
  // One pair of this step inside the support, its data together in the order the loops read them.
  struct Pair {
    Eigen::Matrix<double, dim, 1> gradient;
    double value;
    int j;
  };
  std::vector<Pair> pairs_;
  std::vector<std::size_t> end_;  // row i of this step: pairs_[start_[i], end_[i])
  Positions<dim> built_at_;
};

}  // namespace crushband::sph
