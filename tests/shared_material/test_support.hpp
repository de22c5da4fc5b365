#pragma once
// Helpers shared by the shared_material tests.
#include "crushband/material/material_point.hpp"
#include "crushband/material/presets.hpp"

namespace crushband::material::testing {

inline Parameters preset_or_die(const char* name) { return *preset(name); }

inline ModelOptions mcc_only() {
  ModelOptions o;
  o.damage = false;
  return o;
}

inline Tensor2 diag(double x, double y, double z) { return Eigen::Vector3d(x, y, z).asDiagonal(); }

// Local update: ε̄ is the local ε_eq of the driver's strain.
inline Update local_step(const Parameters& p, const ModelOptions& o, const State& s, const Tensor2& e,
                         bool tangent = false) {
  return update(p, o, s, e, o.damage ? local_equivalent_strain(p, o, s, e) : 0.0, tangent);
}

inline ModelOptions options_with(DamageDriver driver, StressForm form = StressForm::secant) {
  ModelOptions o;
  o.driver = driver;
  o.stress_form = form;
  return o;
}

// The state after the strain `pre`, reached in 20 local steps from the pre-stressed state at σ_c.
inline State preloaded(const Parameters& p, const ModelOptions& o, double confining, const Tensor2& pre) {
  State s = initial_state(p, confining);
  for (int i = 1; i <= 20; ++i) s = local_step(p, o, s, pre * i / 20.0).state;
  return s;
}

}  // namespace crushband::material::testing
