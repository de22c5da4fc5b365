#pragma once
// MPI, p4est and PETSc, started once per process and finalised at its exit: by `crushband fem`
// in every run (which learns its processes from MPI), and by the first FEM solver made elsewhere
// (tests, studies), whose distributed mesh needs them. A start without mpirun costs about 1 s
// here, so the commands without an FEM solver never pay it.
namespace crushband::fem {

// Idempotent; keeps the thread limit set so far. PETSc resets the SIGINT and SIGTERM handlers
// when it starts, so a run starts it before it installs its own (io::InterruptGuard).
void start_parallel_runtime();

// The runtime started before any later member or base is made (a distributed mesh asks MPI
// for its rank, and PETSc's matrix wrapper makes an empty matrix).
struct RuntimeStarted {
  RuntimeStarted() { start_parallel_runtime(); }
};

}  // namespace crushband::fem
