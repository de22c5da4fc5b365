#pragma once
// Ctrl-C and SIGTERM for long runs: while a guard lives, SIGINT and SIGTERM (what a batch
// scheduler sends before it kills) only set a flag that the run polls at the end of a step, so it
// can write its state and a checkpoint before stopping. Shared by the SPH and FEM runs.
namespace crushband::io {

class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  bool requested() const;
  // The signal that asked to stop (SIGINT or SIGTERM), 0 while none has.
  int signal_number() const;

 private:
  void (*previous_interrupt_)(int);
  void (*previous_terminate_)(int);
};

// The shell's exit code of a run stopped by `signal_number`: 128 + the signal (130, 143).
inline int exit_code_of_signal(int signal_number) { return 128 + signal_number; }

}  // namespace crushband::io
