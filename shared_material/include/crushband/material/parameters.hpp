#pragma once
// Material constants (docs/model.md §8 key names) and the switches that select which parts of the
// model a run computes (docs/model.md §1).
#include <string_view>

namespace crushband::material {

struct Parameters {
  double E = 0.0;               // Young's modulus of the intact rock [Pa]
  double nu = 0.0;              // Poisson's ratio
  double rho0 = 0.0;            // initial density [kg/m^3]
  double M = 0.0;               // slope of the critical state line
  double void_ratio = 0.0;      // e, constant (Eq. 17)
  double pc0 = 0.0;             // initial preconsolidation pressure [Pa], < 0
  double theta = 0.0;           // grading index (Eq. 11)
  double k = 0.0;               // de Vree compression/tension ratio (Eq. 2)
  double a = 0.0;               // damage law (Eq. 1)
  double b = 0.0;               // damage law (Eq. 1)
  double lambda = 0.0;          // virgin compression slope
  double kappa_swelling = 0.0;  // swelling slope κ̃
  double lambda_d = 0.0;        // crushing compressibility (Eq. 19)
  double kappa0 = 0.0;          // damage threshold (Eq. 1)
  double kbar = 0.0;            // residual degradation k̄ (Eq. 8)
};

double bulk_modulus(const Parameters& p);   // K0 = E/(3(1 − 2ν))
double shear_modulus(const Parameters& p);  // μ0 = E/(2(1 + ν))
double hardening_coefficient(const Parameters& p);  // ϑ = (1 + e)/(λ − κ̃), Eq. 17
double wave_speed(const Parameters& p);     // c_s = √(E/ρ0), docs/model.md §3

enum class DamageDriver { plastic, total, gated };
enum class StrainReference { initial, stress_free };
enum class StressForm { secant, incremental };
enum class Degradation { quadratic, linear };

struct ModelOptions {
  bool damage = true;
  bool plasticity = true;
  DamageDriver driver = DamageDriver::plastic;
  StrainReference strain_reference = StrainReference::stress_free;
  StressForm stress_form = StressForm::secant;
  Degradation degradation = Degradation::quadratic;
};

std::string_view to_string(DamageDriver v);
std::string_view to_string(StrainReference v);
std::string_view to_string(StressForm v);
std::string_view to_string(Degradation v);

}  // namespace crushband::material
