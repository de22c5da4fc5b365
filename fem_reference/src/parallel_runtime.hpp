#pragma once
// MPI and PETSc, started once per process and finalised at its exit: by `crushband fem` in every
// run (which learns its processes from MPI), and by a solver made elsewhere (tests, studies) only
// when its linear solver is PETSc's. A start without mpirun costs about 1 s here, so the other
// commands never pay it.
namespace crushband::fem {

// Idempotent; keeps the thread limit set so far. PETSc resets the SIGINT and SIGTERM handlers
// when it starts, so a run starts it before it installs its own (io::InterruptGuard).
void start_parallel_runtime();

}  // namespace crushband::fem
