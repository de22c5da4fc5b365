// UMFPACK on a sparsity pattern that stays fixed for the whole run: the symbolic analysis (the
// fill-reducing ordering, which reads only the pattern) is done once, the numeric factorisation
// at every Newton iteration. deal.II's SparseDirectUMFPACK repeats both each time. The arrays
// are the ones it builds (rows sorted, the CSR matrix solved as UMFPACK's Aᵀ). The ordering is
// UMFPACK's "best" (AMD, METIS and CHOLMOD's nested dissection tried, the best kept), not its
// default AMD: on the Tuffeau pattern AMD stays best at 2 mm (22578 dofs), while METIS's nested
// dissection needs 2.2x fewer flops at 1 mm (89253 dofs) and 2.7x fewer at 0.5 mm (354903);
// the extra orderings cost seconds, once per run.
#include <algorithm>
#include <array>
#include <cstdio>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <umfpack.h>

#include "tangent_factorisation.hpp"

namespace crushband::fem {

using namespace dealii;

namespace {

class UmfpackFactorisation final : public TangentFactorisation {
 public:
  UmfpackFactorisation();
  ~UmfpackFactorisation() override;
  UmfpackFactorisation(const UmfpackFactorisation&) = delete;
  UmfpackFactorisation& operator=(const UmfpackFactorisation&) = delete;

  void factorise(const SparseMatrix<double>& matrix) override;
  void solve(ArrayView<double> rhs_and_solution) override;
  std::string name() const override { return "UMFPACK"; }
  std::string describe() const override;

 private:
  void analyse(const SparsityPattern& pattern);
  void free_numeric();

  // The pattern, rows sorted by column; sorted_position[k]: where the k-th stored entry goes.
  std::vector<SuiteSparse_long> row_start, column;
  std::vector<std::size_t> sorted_position;
  std::vector<double> value, rhs;  // the matrix's values; b of a solve
  std::array<double, UMFPACK_CONTROL> control{};
  std::array<double, UMFPACK_INFO> info{};
  void* symbolic = nullptr;
  void* numeric = nullptr;
};

UmfpackFactorisation::UmfpackFactorisation() {
  umfpack_dl_defaults(control.data());
  control[UMFPACK_ORDERING] = UMFPACK_ORDERING_BEST;
}

UmfpackFactorisation::~UmfpackFactorisation() {
  free_numeric();
  if (symbolic) umfpack_dl_free_symbolic(&symbolic);
}

void UmfpackFactorisation::free_numeric() {
  if (numeric) umfpack_dl_free_numeric(&numeric);
  numeric = nullptr;
}

// deal.II stores the diagonal first in each row; UMFPACK wants the columns ascending.
void UmfpackFactorisation::analyse(const SparsityPattern& pattern) {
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

void UmfpackFactorisation::factorise(const SparseMatrix<double>& matrix) {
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

void UmfpackFactorisation::solve(ArrayView<double> x) {
  rhs.assign(x.begin(), x.end());
  const auto status = umfpack_dl_solve(UMFPACK_At, row_start.data(), column.data(), value.data(), x.data(), rhs.data(),
                                       numeric, control.data(), nullptr);
  if (status != UMFPACK_OK) throw std::runtime_error("umfpack_dl_solve returned status " + std::to_string(status));
}

std::string UmfpackFactorisation::describe() const {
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

}  // namespace

std::unique_ptr<TangentFactorisation> make_umfpack_factorisation() { return std::make_unique<UmfpackFactorisation>(); }

}  // namespace crushband::fem
