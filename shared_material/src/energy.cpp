#include "crushband/material/energy.hpp"

namespace crushband::material {

double elastic_norm(const Parameters& p, const Tensor2& e) {
  const double trace = e.trace();
  return bulk_modulus(p) * trace * trace + 2.0 * shear_modulus(p) * (e - trace / 3.0 * Tensor2::Identity()).squaredNorm();
}

double stored_energy(const Parameters& p, Degradation form, const State& s, double confining) {
  const double f = stiffness_factor(p, form, s.damage);
  return 0.5 * (f * elastic_norm(p, s.elastic_strain) - elastic_norm(p, s.initial_elastic_strain)) -
         confining * (s.elastic_strain - s.initial_elastic_strain).trace();
}

StepEnergy step_energy(const Parameters& p, Degradation form, const State& n, const State& next, double confining) {
  const Tensor2 dplastic = next.plastic_strain - n.plastic_strain;
  const double df = stiffness_factor(p, form, n.damage) - stiffness_factor(p, form, next.damage);
  const double q = elastic_norm(p, n.elastic_strain) + elastic_norm(p, next.elastic_strain);
  return {next.stress.cwiseProduct(dplastic).sum(), 0.25 * df * q, confining * dplastic.trace()};
}

}  // namespace crushband::material
