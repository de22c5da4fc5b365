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

// The trial of one update: εᵉ_tr = εᵉ_n + Δε, and the stress it gives at a stiffness factor f:
// secant σ = f Cᵉ:εᵉ_tr (Eq. 12) or incremental σ_n + f Cᵉ:Δε.
struct Trial {
  const ModelOptions& options;
  const State& n;
  const Tangent& ce0;  // intact Cᵉ
  Tensor2 elastic_strain;
  Mandel strain_for_stress;
  Tensor2 stress(double f) const {
    const Tensor2 elastic = from_mandel(f * (ce0 * strain_for_stress));
    return options.stress_form == StressForm::secant ? elastic : Tensor2(n.stress + elastic);
  }
};

// Damage first (Eq. 4): κ grows to ε̄ where it exceeds κ_n; "gated" lets it grow only where the
// trial at d_n is outside the surface.
bool damage_grows(const Parameters& p, const Trial& t, double nonlocal_equivalent_strain) {
  const ModelOptions& o = t.options;
  bool grows = o.damage && nonlocal_equivalent_strain > t.n.kappa;
  if (grows && o.driver == DamageDriver::gated)
    grows = o.plasticity && yield_function(p, t.stress(stiffness_factor(p, o.degradation, t.n.damage)), t.n.pc) > 0.0;
  return grows;
}

// ∂f/∂d, ∂σ_tr/∂d at fixed strain and ∂p_c*/∂d: the tangents' damage terms.
struct DamageSlopes {
  double stiffness = 0.0;
  Mandel trial_stress = Mandel::Zero();
  double pc = 0.0;
};
DamageSlopes damage_slopes(const Parameters& p, const Trial& t, double damage, double pc_star) {
  const double df = stiffness_factor_slope(p, t.options.degradation, damage);
  return {df, Mandel(df * (t.ce0 * t.strain_for_stress)),
          pc_star * degradation_slope(p, t.options.degradation, damage) / p.lambda_d};
}

// The plastic branch (Eqs. 15–20): the return mapping from σ_tr at the damaged moduli, the
// plastic strains, and with tangents ∂σ/∂ε and ∂σ/∂d (returned). False when it does not converge.
bool plastic_update(const Parameters& p, const Trial& t, const Tensor2& sigma_tr, double f, double pc_star,
                    const DamageSlopes* slopes, Update& out, Mandel& dstress_dd) {
  const double K0 = bulk_modulus(p), mu0 = shear_modulus(p);
  const ReturnMappingResult r = return_mapping(p, sigma_tr, f * K0, f * mu0, pc_star);
  out.iterations = r.iterations;
  if (!r.converged) return false;
  State& s = out.state;
  const Tensor2 dplastic = r.multiplier * flow_direction(p, r.stress, r.pc);  // Eq. 20
  s.stress = r.stress;
  s.pc = r.pc;
  s.elastic_strain = t.elastic_strain - dplastic;
  s.plastic_strain = t.n.plastic_strain + dplastic;
  s.plastic_volumetric_strain = t.n.plastic_volumetric_strain + dplastic.trace();
  s.accumulated_plastic_strain = t.n.accumulated_plastic_strain + std::sqrt(2.0 / 3.0) * dplastic.norm();
  if (slopes) {
    out.tangent = r.dstress_dtrial * (f * t.ce0);
    dstress_dd = r.dstress_dtrial * slopes->trial_stress + r.dstress_dbulk * (K0 * slopes->stiffness) +
                 r.dstress_dshear * (mu0 * slopes->stiffness) + r.dstress_dpc * slopes->pc;
  }
  return true;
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
  const Tensor2 elastic_trial = n.elastic_strain + dstrain;
  const Trial t{o, n, intact_elasticity(bulk_modulus(p), shear_modulus(p)), elastic_trial,
                to_mandel(o.stress_form == StressForm::secant ? elastic_trial : dstrain)};

  const bool grows = damage_grows(p, t, nonlocal_equivalent_strain);
  if (grows) {
    s.kappa = nonlocal_equivalent_strain;
    s.damage = damage(p, s.kappa);
  }
  s.damage_growing = grows;

  const double f = stiffness_factor(p, o.degradation, s.damage);
  const Tensor2 sigma_tr = t.stress(f);
  // Without damage growth g(d) is unchanged and p_c* = p_c,n exactly.
  const double pc_star = grows ? preconsolidation_pressure(p, n.pc, 0.0, degradation(p, o.degradation, n.damage),
                                                           degradation(p, o.degradation, s.damage))
                               : n.pc;
  const DamageSlopes slopes = with_tangent ? damage_slopes(p, t, s.damage, pc_star) : DamageSlopes{};

  s.plastic = o.plasticity && yield_function(p, sigma_tr, pc_star) > 0.0;
  Mandel dstress_dd;
  if (!s.plastic) {
    s.stress = sigma_tr;
    s.elastic_strain = elastic_trial;
    s.pc = pc_star;
    if (with_tangent) {
      out.tangent = f * t.ce0;
      dstress_dd = slopes.trial_stress;
    }
  } else if (!plastic_update(p, t, sigma_tr, f, pc_star, with_tangent ? &slopes : nullptr, out, dstress_dd)) {
    out.status = UpdateStatus::return_mapping_failed;
    return out;
  }
  if (with_tangent && grows) out.dstress_dnonlocal = dstress_dd * damage_slope(p, s.kappa);
  return out;
}

}  // namespace crushband::material
