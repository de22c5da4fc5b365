#include "tangent_factorisation.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <stdexcept>
#include <string>

namespace crushband::fem {

using namespace dealii;

TangentFactorisation::TangentFactorisation() {
  umfpack_dl_defaults(control.data());
  control[UMFPACK_ORDERING] = UMFPACK_ORDERING_BEST;
}

TangentFactorisation::~TangentFactorisation() {
  free_numeric();
  if (symbolic) umfpack_dl_free_symbolic(&symbolic);
}

void TangentFactorisation::free_numeric() {
  if (numeric) umfpack_dl_free_numeric(&numeric);
  numeric = nullptr;
}

// deal.II stores the diagonal first in each row; UMFPACK wants the columns ascending.
void TangentFactorisation::analyse(const SparsityPattern& pattern) {
  const auto n = pattern.n_rows();
  row_start.assign(n + 1, 0);
  column.resize(pattern.n_nonzero_elements());
  sorted_position.resize(pattern.n_nonzero_elements());
  value.resize(pattern.n_nonzero_elements());
  std::size_t k = 0;
  std::vector<std::size_t> order;
  for (SparsityPattern::size_type row = 0; row < n; ++row) {
    const auto first = std::size_t(row_start[row]);
    row_start[row + 1] = SuiteSparse_long(first + pattern.row_length(row));
    order.resize(pattern.row_length(row));
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return pattern.column_number(row, a) < pattern.column_number(row, b); });
    for (std::size_t s = 0; s < order.size(); ++s) {
      column[first + s] = SuiteSparse_long(pattern.column_number(row, order[s]));
      sorted_position[k + order[s]] = first + s;
    }
    k += order.size();
  }
}

void TangentFactorisation::factorise(const SparseMatrix<double>& matrix) {
  const bool first = !symbolic;
  if (first) analyse(matrix.get_sparsity_pattern());
  std::size_t k = 0;
  for (SparsityPattern::size_type row = 0; row < matrix.m(); ++row)
    for (auto entry = matrix.begin(row); entry != matrix.end(row); ++entry) value[sorted_position[k++]] = entry->value();
  if (first) {
    const auto n = SuiteSparse_long(matrix.m());
    const auto status = umfpack_dl_symbolic(n, n, row_start.data(), column.data(), value.data(), &symbolic,
                                            control.data(), info.data());
    if (status != UMFPACK_OK) throw std::runtime_error("umfpack_dl_symbolic returned status " + std::to_string(status));
  }
  free_numeric();
  const auto status =
      umfpack_dl_numeric(row_start.data(), column.data(), value.data(), symbolic, &numeric, control.data(), info.data());
  if (status != UMFPACK_OK) {
    free_numeric();
    throw std::runtime_error(status == UMFPACK_WARNING_singular_matrix
                                 ? std::string("the matrix is singular")
                                 : "umfpack_dl_numeric returned status " + std::to_string(status));
  }
}

void TangentFactorisation::solve(Vector<double>& x) const {
  const Vector<double> b(x);
  const auto status = umfpack_dl_solve(UMFPACK_At, row_start.data(), column.data(), value.data(), x.begin(), b.begin(),
                                       numeric, control.data(), nullptr);
  if (status != UMFPACK_OK) throw std::runtime_error("umfpack_dl_solve returned status " + std::to_string(status));
}

std::string TangentFactorisation::describe() const {
  if (!symbolic) return "";
  const auto ordering = int(info[UMFPACK_ORDERING_USED]);
  const char* name = ordering == UMFPACK_ORDERING_AMD       ? "AMD"
                     : ordering == UMFPACK_ORDERING_METIS   ? "METIS"
                     : ordering == UMFPACK_ORDERING_CHOLMOD ? "CHOLMOD"
                                                            : "other";
  char line[160];
  std::snprintf(line, sizeof line, "factorisation: LU of %ld rows, %.4g entries in L+U, %.4g flops, %s ordering\n",
                long(row_start.size()) - 1, info[UMFPACK_LNZ] + info[UMFPACK_UNZ], info[UMFPACK_FLOPS], name);
  return line;
}

}  // namespace crushband::fem
