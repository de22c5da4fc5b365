#pragma once
// Modified Cam-Clay with crushing-coupled hardening: docs/model.md §2.
#include "crushband/material/parameters.hpp"
#include "crushband/material/tensor.hpp"

namespace crushband::material {

// Eq. 15: F = q²/M² + p(p − p_c).
double yield_function(const Parameters& p, const Tensor2& stress, double pc);
// ∂F/∂σ = (2p − p_c)/3·1 + (3/M²)·s (Eq. 20).
Tensor2 flow_direction(const Parameters& p, const Tensor2& stress, double pc);
// H = −ϑ·p·p_c·(2p − p_c): positive on the cap, negative on the dry side.
double plastic_modulus(const Parameters& p, const Tensor2& stress, double pc);
// Exact integration of ṗ_c/p_c = −ϑ ε̇_v^p + g′(d)ḋ/λ_d over a step (corrected Eq. 19).
double preconsolidation_pressure(const Parameters& p, double pc_n, double plastic_volumetric_increment,
                                 double g_n, double g_new);

struct ReturnMappingResult {
  bool converged = false;
  int iterations = 0;
  Tensor2 stress;
  double pc = 0.0;
  double multiplier = 0.0;  // Δφ
  // Sensitivities for the consistent tangent: ∂σ/∂σ_tr, and ∂σ/∂K, ∂σ/∂μ, ∂σ/∂p_c*.
  Tangent dstress_dtrial;
  Mandel dstress_dbulk;
  Mandel dstress_dshear;
  Mandel dstress_dpc;
};

// Closest-point projection in (p, q) (Borja & Lee 1990) from a trial stress outside the surface,
// with moduli K, μ frozen over the step and p_c* the crushing-scaled p_c,n.
ReturnMappingResult return_mapping(const Parameters& p, const Tensor2& trial_stress, double bulk,
                                   double shear, double pc_star);

}  // namespace crushband::material
