#pragma once
// MPI and PETSc for the FEM's PETSc solvers, started once per process and finalised at its exit.
// Only a run that asks for PETSc pays for it (a singleton MPI start costs about 1 s here).
namespace crushband::fem {

// Idempotent; keeps the thread limit set so far. PETSc resets the SIGINT and SIGTERM handlers
// when it starts, so a run starts it before it installs its own (io::InterruptGuard).
void start_parallel_runtime();

}  // namespace crushband::fem
