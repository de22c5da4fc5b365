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

}  // namespace crushband::material::testing
