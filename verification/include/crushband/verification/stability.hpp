#pragma once
// The numerical extremes of the SPH scheme (issue "stability" suite): the particle-scale mode
// of the explicit gradient form (Eq. 33) and the Courant number at which an elastic scene first
// goes unstable.
#include <span>
#include <string>
#include <vector>

#include "crushband/scene/scene.hpp"

namespace crushband::verification {

// ε̄ = ε + l²∇²_Morris ε applied to the checkerboard (−1)^(i+j) on a square block of `cells`²
// particles at k_h: ε̄_i/ε_i in the interior (≥ 2h from the edges) and its extreme over the
// particles of the edge rows.
struct CheckerboardFactor {
  double l_over_delta = 0.0;
  double interior = 0.0;  // 1 + l²λ, λ the Morris eigenvalue of the mode
  double edge = 0.0;      // the most negative factor in the outer row
};
std::vector<CheckerboardFactor> checkerboard_factors(double kh, std::span<const double> l_over_delta, int cells = 40);

// Particle-scale roughness (RMS of f_i minus the mean of its four lattice neighbours, over the
// interior) of ε̄ over that of ε_eq, after `steps` SPH steps of `scene` with gradient damage.
// Above 1 the gradient step adds particle noise instead of removing it.
struct NoiseAmplification {
  double l_over_delta = 0.0;
  double roughness_ratio = 0.0;
  double predicted = 0.0;  // |1 + l²λ| of the checkerboard mode at the scene's k_h
  double solver_factor = 0.0;  // the solver's own check, Solver::gradient_checkerboard_factor()
};
NoiseAmplification gradient_noise_in_run(const scene::Scene& scene, long steps);

// `steps` steps of an elastic copy of `scene` (damage and plasticity off) at Courant number C0:
// unstable when the solver stops (non-finite values, a particle leaving the domain) or a particle
// moves faster than 1 % of the wave speed, far above the platen speed.
struct CourantTrial {
  double courant = 0.0;
  bool stable = true;
  long steps = 0;
  double max_speed_over_wave_speed = 0.0;
  std::string diagnostic;
};
CourantTrial courant_trial(const scene::Scene& scene, double courant, long steps);

}  // namespace crushband::verification
