#pragma once
// The linear solver of the Newton iterations, [fem] linear_solver: the tangent is factorised (or
// its preconditioner set up) once per iteration and then solved for one or more right-hand sides
// (the bordered Newton of the path controls solves two). The sparsity pattern stays that of the
// first call for the whole run, so what depends on it alone is done once.
#include <deal.II/base/array_view.h>
#include <deal.II/lac/petsc_sparse_matrix.h>

#include <mpi.h>

#include <memory>
#include <string>

#include "crushband/scene/scene.hpp"

namespace crushband::fem {

class TangentFactorisation {
 public:
  virtual ~TangentFactorisation() = default;
  // Of `matrix` (PETSc's, its rows distributed over the processes, assembled), whose pattern must
  // be that of the first call. Throws std::runtime_error whose message says "singular" when the
  // matrix is.
  virtual void factorise(const dealii::PETScWrappers::MPI::SparseMatrix& matrix) = 0;
  // x = A⁻¹ b in place with the last factorisation, b and x this process's rows (all on one
  // process); throws std::runtime_error when an iterative solver does not reach its tolerance.
  virtual void solve(dealii::ArrayView<double> rhs_and_solution) = 0;
  virtual std::string name() const = 0;  // "UMFPACK", "MUMPS", "GMRES + BoomerAMG"
  // The last factorisation's size and cost (one line), for the run's phase table.
  virtual std::string describe() const = 0;
};

// UMFPACK on one process, with its symbolic analysis kept for the run (umfpack_factorisation.cpp).
std::unique_ptr<TangentFactorisation> make_umfpack_factorisation();
// MUMPS's LU, or GMRES with BoomerAMG to the relative tolerance, through PETSc
// (petsc_factorisation.cpp), over the processes of `communicator`. MPI and PETSc start on the
// first call (parallel_runtime.hpp).
std::unique_ptr<TangentFactorisation> make_mumps_factorisation(MPI_Comm communicator);
std::unique_ptr<TangentFactorisation> make_gmres_amg_solver(double relative_tolerance, MPI_Comm communicator);
// The one [fem] linear_solver asks for.
std::unique_ptr<TangentFactorisation> make_tangent_factorisation(const scene::FemSettings& settings,
                                                                 MPI_Comm communicator);

}  // namespace crushband::fem
