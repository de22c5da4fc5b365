#pragma once
// Ctrl-C for long runs: while a guard lives, SIGINT only sets a flag that the run polls at the
// end of a step, so it can write its state before stopping. Shared by the SPH and FEM runs.
namespace crushband::io {

class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  bool requested() const;

 private:
  void (*previous_)(int);
};

}  // namespace crushband::io
