#include "crushband/material/bifurcation.hpp"

#include <cmath>
#include <numbers>

#include "crushband/material/cam_clay.hpp"
#include "crushband/material/damage.hpp"

namespace crushband::material {

Tangent continuum_tangent(const Parameters& p, const ModelOptions& o, const State& s) {
  // Rate equations at the state (docs/model.md §1–2):
  //   dσ = fCᵉ:(dε − φ̇F) + S_d·dd,  S_d = ∂σ/∂d at fixed εᵉ (f′Cᵉ:εᵉ for the secant form)
  //   dp_c = −ϑφ̇(2p − p_c)p_c + p_c g′/λ_d·dd
  //   dd = D·(N_ε:dε + φ̇ N_p:F),  D = d′(κ) while κ grows
  // and consistency F:dσ − p·dp_c = 0 gives φ̇ and the tangent below.
  const double f = stiffness_factor(p, o.degradation, s.damage);
  const Tangent ce0 = isotropic_elasticity(bulk_modulus(p), shear_modulus(p));
  const Tangent ce = f * ce0;
  Tangent c = ce;

  const double D = (o.damage && s.damage_growing) ? damage_slope(p, s.kappa) : 0.0;
  Mandel sd = Mandel::Zero(), n_strain = Mandel::Zero(), n_plastic = Mandel::Zero();
  if (D > 0.0) {
    if (o.stress_form == StressForm::secant)
      sd = stiffness_factor_slope(p, o.degradation, s.damage) * (ce0 * to_mandel(s.elastic_strain));
    const Mandel grad = to_mandel(equivalent_strain_gradient(p, damage_driving_strain(o, s, s.strain)));
    (o.driver == DamageDriver::plastic ? n_plastic : n_strain) = grad;
    c += D * sd * n_strain.transpose();
  }
  if (!(o.plasticity && s.plastic)) return c;

  const Mandel F = to_mandel(flow_direction(p, s.stress, s.pc));
  const double pm = mean(s.stress);
  const double Z = F.dot(sd) - pm * s.pc * degradation_slope(p, o.degradation, s.damage) / p.lambda_d;
  const double chi = F.dot(ce * F) + plastic_modulus(p, s.stress, s.pc) - Z * D * n_plastic.dot(F);
  const Mandel left = D * n_plastic.dot(F) * sd - ce * F;
  const Mandel right = ce.transpose() * F + Z * D * n_strain;
  c += left * right.transpose() / chi;
  return c;
}

Eigen::Matrix3d acoustic_tensor(const Tangent& c, double beta) {  // Eq. 44
  const double n[3] = {-std::sin(beta), std::cos(beta), 0.0};
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 2; ++j)
        for (int l = 0; l < 2; ++l) a(i, k) += n[j] * component(c, i, j, k, l) * n[l];
  return a;
}

namespace {
struct RatioAt {
  Tangent c, ce;
  double operator()(double beta) const {
    return acoustic_tensor(c, beta).determinant() / acoustic_tensor(ce, beta).determinant();
  }
};

RatioAt ratio_function(const Parameters& p, const ModelOptions& o, const State& s) {
  const double f = stiffness_factor(p, o.degradation, s.damage);
  return {continuum_tangent(p, o, s), f * isotropic_elasticity(bulk_modulus(p), shear_modulus(p))};
}
}  // namespace

std::vector<BifurcationSample> bifurcation_scan(const Parameters& p, const ModelOptions& o,
                                                const State& s, int n_angles) {
  const RatioAt ratio = ratio_function(p, o, s);
  std::vector<BifurcationSample> out(n_angles);
  for (int i = 0; i < n_angles; ++i) {
    const double beta = std::numbers::pi * (-0.5 + double(i) / (n_angles - 1));
    out[i] = {beta, ratio(beta)};
  }
  return out;
}

BifurcationSample bifurcation_minimum(const Parameters& p, const ModelOptions& o, const State& s) {
  const RatioAt ratio = ratio_function(p, o, s);
  constexpr int n = 361;
  const double step = std::numbers::pi / (n - 1);
  BifurcationSample best{0.0, ratio(0.0)};
  for (int i = 0; i < n; ++i) {
    const double beta = -0.5 * std::numbers::pi + i * step;
    const double r = ratio(beta);
    const double tie = 1e-12 * std::max(1.0, std::abs(r));
    if (r < best.ratio - tie || (std::abs(r - best.ratio) <= tie && beta >= 0.0 && best.beta < 0.0))
      best = {beta, r};
  }
  // Golden-section search on [β − step, β + step].
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = best.beta - step, b = best.beta + step;
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a), f1 = ratio(x1), f2 = ratio(x2);
  for (int it = 0; it < 60; ++it) {
    if (f1 < f2) b = x2, x2 = x1, f2 = f1, x1 = b - phi * (b - a), f1 = ratio(x1);
    else a = x1, x1 = x2, f1 = f2, x2 = a + phi * (b - a), f2 = ratio(x2);
  }
  const double beta = 0.5 * (a + b), r = ratio(beta);
  if (r < best.ratio) best = {beta, r};
  return best;
}

}  // namespace crushband::material
