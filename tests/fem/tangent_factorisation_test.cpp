// The FEM's linear solvers (fem_reference/src/tangent_factorisation.hpp, [fem] linear_solver):
// UMFPACK with its symbolic analysis kept for the run, MUMPS and GMRES + BoomerAMG through PETSc.
// A finite-element pattern (Q2² × Q1, the FEM's element) with unsymmetric, diagonally dominant
// values, so the exact solution is known and the system well conditioned (cond ≲ 10).
#include <gtest/gtest.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "parallel_runtime.hpp"
#include "tangent_factorisation.hpp"

using namespace dealii;
using crushband::fem::TangentFactorisation;
namespace fem = crushband::fem;

namespace {

// The values are made in deal.II's matrix (a = fill, b = a x) and copied into PETSc's, which the
// solvers read: one PETSc matrix for the fixture's life, as the FEM keeps its tangent.
struct FiniteElementPattern : crushband::fem::RuntimeStarted {
  Triangulation<2> mesh;
  FESystem<2> fe{FE_Q<2>(2), 2, FE_Q<2>(1), 1};
  DoFHandler<2> dofs;
  SparsityPattern pattern;
  DynamicSparsityPattern rows;  // all rows, for PETSc's preallocation
  PETScWrappers::MPI::SparseMatrix petsc;
  const PETScWrappers::MPI::SparseMatrix& as_petsc(const SparseMatrix<double>& a) {
    petsc = 0.0;
    for (unsigned row = 0; row < a.m(); ++row)
      for (auto e = a.begin(row); e != a.end(row); ++e) petsc.set(row, e->column(), e->value());
    petsc.compress(VectorOperation::insert);
    return petsc;
  }
  FiniteElementPattern() {
    GridGenerator::subdivided_hyper_rectangle(mesh, {7, 14}, Point<2>(0, 0), Point<2>(7e-3, 14e-3));
    dofs.reinit(mesh);
    dofs.distribute_dofs(fe);
    DoFRenumbering::Cuthill_McKee(dofs);
    DynamicSparsityPattern dsp(dofs.n_dofs());
    DoFTools::make_sparsity_pattern(dofs, dsp);
    pattern.copy_from(dsp);
    rows.reinit(dofs.n_dofs(), dofs.n_dofs(), complete_index_set(dofs.n_dofs()));
    DoFTools::make_sparsity_pattern(dofs, rows);
    petsc.reinit(complete_index_set(dofs.n_dofs()), complete_index_set(dofs.n_dofs()), rows, MPI_COMM_WORLD);
  }
};

// Off-diagonal entries uniform in ±1, each diagonal entry twice its row's off-diagonal sum.
void fill_diagonally_dominant(SparseMatrix<double>& a, std::mt19937& random) {
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  for (unsigned row = 0; row < a.m(); ++row) {
    double off_diagonal = 0.0;
    for (auto e = a.begin(row); e != a.end(row); ++e)
      if (e->column() != row) e->value() = entry(random), off_diagonal += std::abs(e->value());
    a.set(row, row, 2.0 * off_diagonal + 1.0);
  }
}

// max |x − x_exact| after factorising a and solving a x = a x_exact.
double solution_error(TangentFactorisation& lu, FiniteElementPattern& fe, const SparseMatrix<double>& a,
                      std::mt19937& random) {
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  Vector<double> exact(a.m()), x(a.m());
  for (auto& v : exact) v = entry(random);
  a.vmult(x, exact);
  lu.factorise(fe.as_petsc(a));
  lu.solve(make_array_view(x));
  x -= exact;
  return x.linfty_norm();
}

}  // namespace

struct Backend {
  const char* name;
  std::function<std::unique_ptr<TangentFactorisation>()> make;
  // ‖x − x_exact‖∞ bound at cond ≲ 10: round-off for the LUs; for GMRES, stopped at a relative
  // residual of 1e-12, cond · 1e-12 · ‖x‖₂ with ‖x‖₂ ≤ √n ≈ 40.
  double error_bound;
  friend void PrintTo(const Backend& b, std::ostream* os) { *os << b.name; }
};

class LinearSolver : public testing::TestWithParam<Backend> {};

// Solves a x = b, and again after new values on the same pattern, which reuse the first call's
// analysis of the pattern (UMFPACK's pattern and ordering, MUMPS's symbolic factorisation).
TEST_P(LinearSolver, SolvesAFiniteElementSystemAndItsRefactorisationWithNewValues) {
  FiniteElementPattern fe;
  SparseMatrix<double> a(fe.pattern);
  std::mt19937 random(2026);
  const auto lu = GetParam().make();
  fill_diagonally_dominant(a, random);
  EXPECT_LT(solution_error(*lu, fe, a, random), GetParam().error_bound);
  fill_diagonally_dominant(a, random);
  EXPECT_LT(solution_error(*lu, fe, a, random), GetParam().error_bound);
  EXPECT_NE(lu->describe().find(std::to_string(a.m())), std::string::npos) << lu->describe();
}

// A zero row is reported, not solved: as singular by the LUs, and by GMRES as singular or as short
// of its tolerance.
TEST_P(LinearSolver, ASingularMatrixThrowsNamingIt) {
  FiniteElementPattern fe;
  SparseMatrix<double> a(fe.pattern);
  std::mt19937 random(7);
  fill_diagonally_dominant(a, random);
  for (auto e = a.begin(3); e != a.end(3); ++e) e->value() = 0.0;
  const auto lu = GetParam().make();
  const bool iterative = lu->name().find("GMRES") != std::string::npos;
  try {
    lu->factorise(fe.as_petsc(a));
    Vector<double> x(a.m());
    x = 1.0;
    lu->solve(make_array_view(x));
    FAIL() << "a matrix with a zero row was solved by " << lu->name();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("singular") != std::string::npos ||
                (iterative && what.find("linear_tolerance") != std::string::npos))
        << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Backends, LinearSolver,
    testing::Values(
        Backend{"umfpack", [] { return fem::make_umfpack_factorisation(); }, 1e-12},
        Backend{"mumps", [] { return fem::make_mumps_factorisation(MPI_COMM_WORLD); }, 1e-12},
        Backend{"gmres_amg", [] { return fem::make_gmres_amg_solver(1e-12, MPI_COMM_WORLD); }, 1e-10}),
    [](const testing::TestParamInfo<Backend>& info) { return std::string(info.param.name); });
