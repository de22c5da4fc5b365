#include "crushband/material/parameters.hpp"

#include <cmath>

namespace crushband::material {

double bulk_modulus(const Parameters& p) { return p.E / (3.0 * (1.0 - 2.0 * p.nu)); }
double shear_modulus(const Parameters& p) { return p.E / (2.0 * (1.0 + p.nu)); }
double hardening_coefficient(const Parameters& p) {
  return (1.0 + p.void_ratio) / (p.lambda - p.kappa_swelling);
}
double wave_speed(const Parameters& p) { return std::sqrt(p.E / p.rho0); }

std::string_view to_string(DamageDriver v) {
  switch (v) {
    case DamageDriver::plastic: return "plastic";
    case DamageDriver::total: return "total";
    case DamageDriver::gated: return "gated";
  }
  return "?";
}
std::string_view to_string(StrainReference v) {
  return v == StrainReference::initial ? "initial" : "stress_free";
}
std::string_view to_string(StressForm v) { return v == StressForm::secant ? "secant" : "incremental"; }
std::string_view to_string(Degradation v) { return v == Degradation::quadratic ? "quadratic" : "linear"; }

}  // namespace crushband::material
