// The PETSc linear solvers of [fem] linear_solver, over the run's processes: MUMPS's LU (KSPPREONLY with
// PCLU, as deal.II's SparseDirectMUMPS sets it up, but with the factorisation its own step so
// that a singular tangent is caught there and both right-hand sides of a bordered step reuse
// it), and GMRES right-preconditioned by BoomerAMG, converged on the true residual. PETSc keeps
// the symbolic analysis while the nonzero pattern stays the same.
#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/lac/petsc_sparse_matrix.h>

#include <petscksp.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "parallel_runtime.hpp"
#include "tangent_factorisation.hpp"

namespace crushband::fem {

using namespace dealii;

void start_parallel_runtime() {
  static std::unique_ptr<Utilities::MPI::MPI_InitFinalize> runtime;
  if (runtime) return;
  static int argc = 1;
  static char program[] = "crushband";
  static char* arguments[] = {program, nullptr};
  static char** argv = arguments;
  runtime = std::make_unique<Utilities::MPI::MPI_InitFinalize>(argc, argv, MultithreadInfo::n_threads());
}

namespace {

void check(PetscErrorCode code, const char* call) {
  if (code != 0) throw std::runtime_error(std::string(call) + " returned PETSc error " + std::to_string(code));
}

// A KSP on the assembled PETSc matrix; the subclasses choose the method.
class PetscTangent : private RuntimeStarted, public TangentFactorisation {
 public:
  explicit PetscTangent(MPI_Comm communicator) {
    check(KSPCreate(communicator, &ksp), "KSPCreate");
    check(KSPGetPC(ksp, &pc), "KSPGetPC");
  }
  ~PetscTangent() override {
    KSPDestroy(&ksp);
    VecDestroy(&rhs);
    VecDestroy(&x);
  }
  PetscTangent(const PetscTangent&) = delete;
  PetscTangent& operator=(const PetscTangent&) = delete;

  void factorise(const PETScWrappers::MPI::SparseMatrix& matrix) override {
    Mat a = matrix;
    if (!rhs) {
      check(MatCreateVecs(a, &x, &rhs), "MatCreateVecs");
      rows = PetscInt(matrix.m());
    }
    check(KSPSetOperators(ksp, a, a), "KSPSetOperators");
    check(KSPSetUp(ksp), "KSPSetUp");
    PCFailedReason reason;
    check(PCGetFailedReason(pc, &reason), "PCGetFailedReason");
    if (reason != PC_NOERROR)
      throw std::runtime_error(reason == PC_FACTOR_NUMERIC_ZEROPIVOT || reason == PC_FACTOR_STRUCT_ZEROPIVOT
                                   ? std::string("the matrix is singular")
                                   : "the set-up of " + name() + " failed (PETSc's PCFailedReason " +
                                         std::to_string(int(reason)) + ")");
  }

  // b's owned rows in, x's out.
  void solve(ArrayView<double> rhs_and_solution) override {
    PetscInt owned = 0;
    check(VecGetLocalSize(rhs, &owned), "VecGetLocalSize");
    if (rhs_and_solution.size() != std::size_t(owned))
      throw std::logic_error("a right-hand side of " + std::to_string(rhs_and_solution.size()) + " rows for " +
                             std::to_string(owned));
    PetscScalar* values;
    check(VecGetArray(rhs, &values), "VecGetArray");
    std::copy(rhs_and_solution.begin(), rhs_and_solution.end(), values);
    check(VecRestoreArray(rhs, &values), "VecRestoreArray");
    check(KSPSolve(ksp, rhs, x), "KSPSolve");
    KSPConvergedReason reason;
    check(KSPGetConvergedReason(ksp, &reason), "KSPGetConvergedReason");
    if (reason < 0) throw std::runtime_error(failure(reason));
    const PetscScalar* solution;
    check(VecGetArrayRead(x, &solution), "VecGetArrayRead");
    std::copy(solution, solution + rhs_and_solution.size(), rhs_and_solution.begin());
    check(VecRestoreArrayRead(x, &solution), "VecRestoreArrayRead");
  }

 protected:
  virtual std::string failure(KSPConvergedReason reason) const {
    return name() + " did not solve (PETSc's KSPConvergedReason " + std::to_string(int(reason)) + ")";
  }
  KSP ksp = nullptr;
  PC pc = nullptr;
  PetscInt rows = 0;  // of the matrix

 private:
  Vec rhs = nullptr, x = nullptr;  // made on the first factorisation, with the matrix's rows
};

class MumpsFactorisation final : public PetscTangent {
 public:
  explicit MumpsFactorisation(MPI_Comm communicator) : PetscTangent(communicator) {
    check(KSPSetType(ksp, KSPPREONLY), "KSPSetType");
    check(PCSetType(pc, PCLU), "PCSetType");
    check(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS), "PCFactorSetMatSolverType");
  }
  std::string name() const override { return "MUMPS"; }
  // INFOG(29): entries in the factors; RINFOG(3): flops of the elimination.
  std::string describe() const override {
    Mat factor;
    PetscInt entries = 0, factor_rows = 0;
    PetscReal flops = 0.0;
    if (PCFactorGetMatrix(pc, &factor) != 0 || MatMumpsGetInfog(factor, 29, &entries) != 0 ||
        MatMumpsGetRinfog(factor, 3, &flops) != 0 || MatGetSize(factor, &factor_rows, nullptr) != 0)
      return "";
    char line[160];
    std::snprintf(line, sizeof line, "factorisation: MUMPS LU of %ld rows, %.4g entries in L+U, %.4g flops\n",
                  long(factor_rows), double(entries), double(flops));
    return line;
  }
};

class GmresAmgSolver final : public PetscTangent {
 public:
  GmresAmgSolver(double relative_tolerance, MPI_Comm communicator)
      : PetscTangent(communicator), tolerance(relative_tolerance) {
    check(KSPSetType(ksp, KSPGMRES), "KSPSetType");
    check(KSPSetPCSide(ksp, PC_RIGHT), "KSPSetPCSide");
    check(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
    check(KSPSetTolerances(ksp, tolerance, 0.0, PETSC_DEFAULT, max_iterations), "KSPSetTolerances");
    check(PCSetType(pc, PCHYPRE), "PCSetType");
    check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType");
  }
  std::string name() const override { return "GMRES + BoomerAMG"; }
  std::string describe() const override {
    PetscInt iterations = 0;
    KSPGetIterationNumber(ksp, &iterations);
    char line[160];
    std::snprintf(line, sizeof line,
                  "linear solver: GMRES + BoomerAMG on %ld rows to %.3g relative, %ld iterations in the last solve\n",
                  long(rows), tolerance, long(iterations));
    return line;
  }

 private:
  std::string failure(KSPConvergedReason reason) const override {
    char line[200];
    std::snprintf(line, sizeof line,
                  "GMRES + BoomerAMG did not reach fem.linear_tolerance = %.3g in %d iterations (PETSc's "
                  "KSPConvergedReason %d)",
                  tolerance, max_iterations, int(reason));
    return line;
  }
  static constexpr int max_iterations = 2000;
  double tolerance;
};

}  // namespace

std::unique_ptr<TangentFactorisation> make_mumps_factorisation(MPI_Comm communicator) {
  return std::make_unique<MumpsFactorisation>(communicator);
}

std::unique_ptr<TangentFactorisation> make_gmres_amg_solver(double relative_tolerance, MPI_Comm communicator) {
  return std::make_unique<GmresAmgSolver>(relative_tolerance, communicator);
}

std::unique_ptr<TangentFactorisation> make_tangent_factorisation(const scene::FemSettings& settings,
                                                                 MPI_Comm communicator) {
  switch (settings.linear_solver) {
    case scene::LinearSolver::mumps: return make_mumps_factorisation(communicator);
    case scene::LinearSolver::gmres_amg: return make_gmres_amg_solver(settings.linear_tolerance, communicator);
    case scene::LinearSolver::umfpack: break;
  }
  return make_umfpack_factorisation();
}

}  // namespace crushband::fem
