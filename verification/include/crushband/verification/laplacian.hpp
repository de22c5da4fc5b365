#pragma once
// Convergence of the Morris Laplacian (docs/model.md §3, the operator of the gradient form, Eq. 33)
// on smooth fields, with the three regimes of its truncation error (Quinlan, Basa & Lastiwka
// 2006, Int. J. Numer. Meth. Eng. 66; Fatehi & Manzari 2011, Comput. Math. Appl. 61):
// at fixed k_h on a lattice the error stalls at a discrete floor set by the lattice sums; at
// fixed h it falls to the continuum floor O(h²) of the kernel integral; on a disordered set at
// fixed k_h it grows as Δ shrinks, because Σ_j V_j (f_i − f_j) x_ij·∇W_ij/|x_ij|² keeps a
// first-derivative term of order (disorder/h)·|∇f| that no longer cancels by symmetry.
#include <cstdint>
#include <string>

namespace crushband::verification {

enum class TestField {
  quadratic,  // f = x² + y² on the unit square, ∇²f = 4: errors in the interior (≥ 2h from the edge)
  sine,       // f = sin 2πx · sin 2πy on the periodic unit square (periodic images), ∇²f = −8π² f
  quadratic_surface,  // f = x² + y², errors on the outer row of particles (the truncated kernel)
};

struct LaplacianSetup {
  TestField field = TestField::sine;
  int cells = 20;          // particles per side, Δ = 1/cells
  double h = 0.075;        // smoothing length
  double disorder = 0.0;   // each coordinate moved by U(−disorder, disorder)·Δ
  std::uint64_t seed = 1;  // of the disorder
};

struct LaplacianError {
  double delta = 0.0, h = 0.0;
  long evaluated = 0;   // particles where the error is measured
  double l2 = 0.0;      // √(Σ(L_h f − ∇²f)² / Σ(∇²f)²) over them
  double max = 0.0;     // max |L_h f − ∇²f| / max |∇²f|
};

LaplacianError morris_laplacian_error(const LaplacianSetup& setup);

std::string to_string(TestField f);

}  // namespace crushband::verification
