#pragma once
// Damage, equivalent strain and degradation: docs/model.md §1.
#include "crushband/material/parameters.hpp"
#include "crushband/material/tensor.hpp"

namespace crushband::material {

// Eq. 1: d(κ), zero up to κ0.
double damage(const Parameters& p, double kappa);
// dd/dκ of Eq. 1 (zero for κ ≤ κ0).
double damage_slope(const Parameters& p, double kappa);

// Eq. 2 (de Vree), isotropic compression gives exactly 0.
double equivalent_strain(const Parameters& p, const Tensor2& strain);
// ∂ε_eq/∂ε; at the apex of the cone (zero deviator and I1 ≤ 0) the subgradient of the linear
// part is returned.
Tensor2 equivalent_strain_gradient(const Parameters& p, const Tensor2& strain);

// Eq. 8, or the linear option (1 − k̄)(1 − d) + k̄ (Peerlings' benchmark with k̄ = 0).
double degradation(const Parameters& p, Degradation form, double d);
double degradation_slope(const Parameters& p, Degradation form, double d);

// f(d) = 1 − θ(1 − g(d)), Eq. 12/18. With θ = 1 and k̄ = 0 it reaches 0 at d = 1: the point
// then carries no stress; no code divides by f.
double stiffness_factor(const Parameters& p, Degradation form, double d);
double stiffness_factor_slope(const Parameters& p, Degradation form, double d);

}  // namespace crushband::material
