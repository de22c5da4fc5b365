#pragma once
// UMFPACK on a sparsity pattern that stays fixed for the whole run: the symbolic analysis (the
// fill-reducing ordering, which reads only the pattern) is done once, the numeric factorisation
// at every Newton iteration. deal.II's SparseDirectUMFPACK repeats both each time. The arrays
// are the ones it builds (rows sorted, the CSR matrix solved as UMFPACK's Aᵀ, default control),
// so factors and solutions are the same bit for bit.
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <vector>

#include <umfpack.h>

namespace crushband::fem {

class TangentFactorisation {
 public:
  TangentFactorisation();
  ~TangentFactorisation();
  TangentFactorisation(const TangentFactorisation&) = delete;
  TangentFactorisation& operator=(const TangentFactorisation&) = delete;

  // LU of `matrix`, whose pattern must be the one of the first call. Throws std::runtime_error
  // with UMFPACK's status when the matrix is singular.
  void factorise(const dealii::SparseMatrix<double>& matrix);
  // x = A⁻¹ b in place, with the last factorisation.
  void solve(dealii::Vector<double>& rhs_and_solution) const;

 private:
  void analyse(const dealii::SparsityPattern& pattern);
  void free_numeric();

  // The pattern, rows sorted by column; sorted_position[k]: where the k-th stored entry goes.
  std::vector<SuiteSparse_long> row_start, column;
  std::vector<std::size_t> sorted_position;
  std::vector<double> value;
  std::array<double, UMFPACK_CONTROL> control{};
  void* symbolic = nullptr;
  void* numeric = nullptr;
};

}  // namespace crushband::fem
