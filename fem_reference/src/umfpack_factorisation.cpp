// UMFPACK on a sparsity pattern that stays fixed for the whole run: the symbolic analysis (the
// fill-reducing ordering, which reads only the pattern) is done once, the numeric factorisation
// at every Newton iteration. deal.II's SparseDirectUMFPACK repeats both each time. The arrays
// are the ones it builds (rows sorted, the CSR matrix solved as UMFPACK's Aᵀ). The ordering is
// UMFPACK's "best" (AMD, METIS and CHOLMOD's nested dissection tried, the best kept), not its
// default AMD: on the Tuffeau pattern AMD stays best at 2 mm (22578 dofs), while METIS's nested
// dissection needs 2.2x fewer flops at 1 mm (89253 dofs) and 2.7x fewer at 0.5 mm (354903);
// the extra orderings cost seconds, once per run. The matrix is PETSc's on one process, read row by
// row (MatGetRow gives the columns ascending, as UMFPACK wants them).
#include <algorithm>
#include <array>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <petscmat.h>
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

  void factorise(const PETScWrappers::MPI::SparseMatrix& matrix) override;
  void solve(ArrayView<double> rhs_and_solution) override;
  std::string name() const override { return "UMFPACK"; }
  std::string describe() const override;

 private:
  // Reads the matrix's values, and its pattern when `pattern` (true on the first call); false
  // when the pattern is not that of the first call.
  bool read(Mat matrix, bool pattern);
  void free_numeric();

  std::vector<SuiteSparse_long> row_start, column;  // the pattern (compressed rows)
  std::vector<double> value, rhs;                   // the matrix's values; b of a solve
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

bool UmfpackFactorisation::read(Mat matrix, bool pattern) {
  PetscInt n = 0;
  if (MatGetSize(matrix, &n, nullptr) != 0) throw std::runtime_error("MatGetSize failed");
  if (pattern) row_start.assign(std::size_t(n) + 1, 0), column.clear(), value.clear();
  std::size_t k = 0;
  for (PetscInt row = 0; row < n; ++row) {
    PetscInt length = 0;
    const PetscInt* columns = nullptr;
    const PetscScalar* values = nullptr;
    if (MatGetRow(matrix, row, &length, &columns, &values) != 0) throw std::runtime_error("MatGetRow failed");
    const bool same = pattern || (row_start[std::size_t(row) + 1] - row_start[std::size_t(row)] == length &&
                                  std::equal(columns, columns + length, column.begin() + std::ptrdiff_t(k)));
    if (pattern) {
      column.insert(column.end(), columns, columns + length);
      value.insert(value.end(), values, values + length);
      row_start[std::size_t(row) + 1] = SuiteSparse_long(column.size());
    } else if (same) {
      std::copy(values, values + length, value.begin() + std::ptrdiff_t(k));
    }
    k += std::size_t(length);
    MatRestoreRow(matrix, row, &length, &columns, &values);
    if (!same) return false;
  }
  return true;
}

void UmfpackFactorisation::factorise(const PETScWrappers::MPI::SparseMatrix& matrix) {
  const bool first = !symbolic;
  if (!read(matrix, first)) throw std::logic_error("UMFPACK: the tangent's pattern changed after the first call");
  if (first) {
    const auto n = SuiteSparse_long(row_start.size() - 1);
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
