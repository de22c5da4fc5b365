#include "crushband/material/material_point.hpp"

#include <cmath>

#include "crushband/material/cam_clay.hpp"
#include "crushband/material/damage.hpp"

namespace crushband::material {

State initial_state(const Parameters& p, double confining, double pc0) {
  State s;
  s.stress = confining * Tensor2::Identity();
  s.initial_elastic_strain = confining / (3.0 * bulk_modulus(p)) * Tensor2::Identity();
  s.elastic_strain = s.initial_elastic_strain;
  s.kappa = p.kappa0;
  s.pc = pc0;
  return s;
}

namespace {
// Cᵉ(K0, μ0), built once per thread for the parameters in use (every point of a run shares them).
const Tangent& intact_elasticity(double bulk, double shear) {
  thread_local double cached_bulk = 0.0, cached_shear = 0.0;
  thread_local Tangent cached = Tangent::Zero();
  if (bulk != cached_bulk || shear != cached_shear) {
    cached = isotropic_elasticity(bulk, shear);
    cached_bulk = bulk;
    cached_shear = shear;
  }
  return cached;
}
}  // namespace

Update update(const Parameters& p, const ModelOptions& o, const State& n, const Tensor2& strain_new,
              double nonlocal_equivalent_strain, bool with_tangent) {
  Update out;
  State& s = out.state;
  s = n;
  if (!strain_new.allFinite() || !std::isfinite(nonlocal_equivalent_strain)) {
    out.status = UpdateStatus::invalid_input;
    return out;
  }
  s.strain = strain_new;
  const Tensor2 dstrain = strain_new - n.strain;
  const double K0 = bulk_modulus(p), mu0 = shear_modulus(p);
  const Tangent& ce0 = intact_elasticity(K0, mu0);

  // Trial stress at damage d: secant σ = f Cᵉ:εᵉ_tr (Eq. 12) or incremental σ_n + f Cᵉ:Δε.
  const Tensor2 elastic_trial = n.elastic_strain + dstrain;
  const Mandel strain_for_stress =
      to_mandel(o.stress_form == StressForm::secant ? elastic_trial : dstrain);
  auto trial_stress = [&](double f) {
    const Tensor2 elastic = from_mandel(f * (ce0 * strain_for_stress));
    return o.stress_form == StressForm::secant ? elastic : Tensor2(n.stress + elastic);
  };

  // Damage first (Eq. 4). "gated" lets κ grow only where the trial at d_n is outside the surface.
  bool grows = o.damage && nonlocal_equivalent_strain > n.kappa;
  if (grows && o.driver == DamageDriver::gated) {
    const double f_n = stiffness_factor(p, o.degradation, n.damage);
    grows = o.plasticity && yield_function(p, trial_stress(f_n), n.pc) > 0.0;
  }
  if (grows) {
    s.kappa = nonlocal_equivalent_strain;
    s.damage = damage(p, s.kappa);
  }
  s.damage_growing = grows;

  const double f = stiffness_factor(p, o.degradation, s.damage);
  const double K = f * K0, mu = f * mu0;
  const Tensor2 sigma_tr = trial_stress(f);
  // Without damage growth g(d) is unchanged and p_c* = p_c,n exactly.
  const double pc_star = grows ? preconsolidation_pressure(p, n.pc, 0.0, degradation(p, o.degradation, n.damage),
                                                           degradation(p, o.degradation, s.damage))
                               : n.pc;

  // ∂σ_tr/∂d at fixed strain, and ∂p_c*/∂d (for the tangents only).
  const double df = with_tangent ? stiffness_factor_slope(p, o.degradation, s.damage) : 0.0;
  const Mandel dtrial_dd = with_tangent ? Mandel(df * (ce0 * strain_for_stress)) : Mandel::Zero();
  const double dpc_dd = with_tangent ? pc_star * degradation_slope(p, o.degradation, s.damage) / p.lambda_d : 0.0;

  const bool plastic = o.plasticity && yield_function(p, sigma_tr, pc_star) > 0.0;
  s.plastic = plastic;
  Mandel dstress_dd;
  if (!plastic) {
    s.stress = sigma_tr;
    s.elastic_strain = elastic_trial;
    s.pc = pc_star;
    if (with_tangent) {
      out.tangent = f * ce0;
      dstress_dd = dtrial_dd;
    }
  } else {
    const ReturnMappingResult r = return_mapping(p, sigma_tr, K, mu, pc_star);
    out.iterations = r.iterations;
    if (!r.converged) {
      out.status = UpdateStatus::return_mapping_failed;
      return out;
    }
    const Tensor2 dplastic = r.multiplier * flow_direction(p, r.stress, r.pc);  // Eq. 20
    s.stress = r.stress;
    s.pc = r.pc;
    s.elastic_strain = elastic_trial - dplastic;
    s.plastic_strain = n.plastic_strain + dplastic;
    s.plastic_volumetric_strain = n.plastic_volumetric_strain + dplastic.trace();
    s.accumulated_plastic_strain = n.accumulated_plastic_strain + std::sqrt(2.0 / 3.0) * dplastic.norm();
    if (with_tangent) {
      out.tangent = r.dstress_dtrial * (f * ce0);
      dstress_dd = r.dstress_dtrial * dtrial_dd + r.dstress_dbulk * (K0 * df) +
                   r.dstress_dshear * (mu0 * df) + r.dstress_dpc * dpc_dd;
    }
  }
  if (with_tangent && grows) out.dstress_dnonlocal = dstress_dd * damage_slope(p, s.kappa);
  return out;
}

}  // namespace crushband::material
