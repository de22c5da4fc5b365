#include <cmath>

#include "crushband/material/damage.hpp"
#include "crushband/material/material_point.hpp"

namespace crushband::material {

Tensor2 damage_driving_strain(const ModelOptions& o, const State& state_n, const Tensor2& strain_new) {
  if (o.driver == DamageDriver::plastic) return state_n.plastic_strain;
  if (o.strain_reference == StrainReference::stress_free) return strain_new + state_n.initial_elastic_strain;
  return strain_new;
}

double local_equivalent_strain(const Parameters& p, const ModelOptions& o, const State& state_n,
                               const Tensor2& strain_new) {
  return equivalent_strain(p, damage_driving_strain(o, state_n, strain_new));
}

DrivingStrain equivalent_strain_before_update(const Parameters& p, const ModelOptions& o, const State& state_n,
                                              const Tensor2& strain_new) {
  const Tensor2 driving = damage_driving_strain(o, state_n, strain_new);
  DrivingStrain out;
  out.value = equivalent_strain(p, driving);
  if (o.driver != DamageDriver::plastic) out.dstrain = to_mandel(equivalent_strain_gradient(p, driving));
  return out;
}

namespace {
// ∂εᵖ_n+1/∂ε_n+1 and ∂εᵖ_n+1/∂ε̄ from the update's tangents. With y = (fCᵉ)⁻¹:(σ − σ_ref),
// σ_ref = 0 (secant, y = εᵉ_n+1) or σ_n (incremental, y = Δεᵉ), εᵖ_n+1 = ε_n+1 − y + const, so
//   ∂εᵖ/∂ε = I − (fCᵉ)⁻¹:T,   ∂εᵖ/∂ε̄ = −(fCᵉ)⁻¹:∂σ/∂ε̄ + y·(f′/f)·∂d/∂ε̄
// (T = ∂σ/∂ε at fixed ε̄, ∂d/∂ε̄ = d′(κ) where κ grew). An elastic step leaves εᵖ where it was.
struct PlasticStrainSlopes {
  Tangent dstrain;
  Mandel dnonlocal;
};

PlasticStrainSlopes plastic_strain_slopes(const Parameters& p, const ModelOptions& o, const State& n,
                                          const Update& u) {
  const State& s = u.state;
  const double f = stiffness_factor(p, o.degradation, s.damage);
  // (3K P_vol + 2μ P_dev)⁻¹ = P_vol/(3K) + P_dev/(2μ): the isotropic tensor with K' = 1/(9K), μ' = 1/(4μ).
  const Tangent compliance = isotropic_elasticity(1.0 / (9.0 * f * bulk_modulus(p)), 1.0 / (4.0 * f * shear_modulus(p)));
  const Tensor2 reference = o.stress_form == StressForm::secant ? Tensor2(Tensor2::Zero()) : n.stress;
  const Mandel y = compliance * to_mandel(s.stress - reference);
  const double dd = s.damage_growing ? damage_slope(p, s.kappa) : 0.0;
  const double df_over_f = stiffness_factor_slope(p, o.degradation, s.damage) / f;
  return {Tangent::Identity() - compliance * u.tangent, -compliance * u.dstress_dnonlocal + y * (df_over_f * dd)};
}
}  // namespace

DrivingStrain equivalent_strain_after_update(const Parameters& p, const ModelOptions& o, const State& state_n,
                                             const Update& u) {
  if (o.driver != DamageDriver::plastic) return equivalent_strain_before_update(p, o, state_n, u.state.strain);
  DrivingStrain out;
  out.value = equivalent_strain(p, u.state.plastic_strain);
  // A fully degraded point (f = 0, θ = 1, k̄ = 0) carries no stress: εᵖ no longer moves with ε.
  if (!u.state.plastic || stiffness_factor(p, o.degradation, u.state.damage) <= 0.0) return out;
  const PlasticStrainSlopes slopes = plastic_strain_slopes(p, o, state_n, u);
  const Mandel gradient = to_mandel(equivalent_strain_gradient(p, u.state.plastic_strain));
  out.dstrain = slopes.dstrain.transpose() * gradient;
  out.dnonlocal = gradient.dot(slopes.dnonlocal);
  return out;
}

Tensor2 predicted_plastic_strain(const Parameters& p, const ModelOptions& o, const State& state_n,
                                 const Tensor2& strain_new) {
  // ε̄ = κ_n cannot raise κ (Eq. 4), so the update keeps d_n.
  return update(p, o, state_n, strain_new, state_n.kappa, false).state.plastic_strain;
}

double predicted_equivalent_strain(const Parameters& p, const ModelOptions& o, const State& state_n,
                                   const Tensor2& strain_new) {
  if (o.driver != DamageDriver::plastic) return local_equivalent_strain(p, o, state_n, strain_new);
  return equivalent_strain(p, predicted_plastic_strain(p, o, state_n, strain_new));
}

}  // namespace crushband::material
