#pragma once
// UMFPACK on a sparsity pattern that stays fixed for the whole run: the symbolic analysis (the
// fill-reducing ordering, which reads only the pattern) is done once, the numeric factorisation
// at every Newton iteration. deal.II's SparseDirectUMFPACK repeats both each time. The arrays
// are the ones it builds (rows sorted, the CSR matrix solved as UMFPACK's Aᵀ). The ordering is
// UMFPACK's "best" (AMD, METIS and CHOLMOD's nested dissection tried, the best kept), not its
// default AMD: on the Tuffeau pattern AMD stays best at 2 mm (22578 dofs), while METIS's nested
// dissection needs 2.2x fewer flops at 1 mm (89253 dofs) and 2.7x fewer at 0.5 mm (354903);
// the extra orderings cost seconds, once per run.
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <string>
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
  // The last factorisation's size and ordering, for the run's phase table.
  std::string describe() const;

 private:
  void analyse(const dealii::SparsityPattern& pattern);
  void free_numeric();

  // The pattern, rows sorted by column; sorted_position[k]: where the k-th stored entry goes.
  std::vector<SuiteSparse_long> row_start, column;
  std::vector<std::size_t> sorted_position;
  std::vector<double> value;
  std::array<double, UMFPACK_CONTROL> control{};
  std::array<double, UMFPACK_INFO> info{};
  void* symbolic = nullptr;
  void* numeric = nullptr;
};

}  // namespace crushband::fem
