// Grain crushing coupled to hardening (MODEL.md §1–2): isotropic compression does not damage;
// p_c = p_c0·exp(−ϑ ε_v^p)·exp((g(d) − 1)/λ_d) holds at every step of any path.
#include <gtest/gtest.h>

#include "crushband/material/damage.hpp"
#include "test_support.hpp"

using namespace crushband::material;
using namespace crushband::material::testing;

namespace {
double pc_closed_form(const Parameters& p, const ModelOptions& o, const State& s) {
  return p.pc0 * std::exp(-hardening_coefficient(p) * s.plastic_volumetric_strain) *
         std::exp((degradation(p, o.degradation, s.damage) - 1.0) / p.lambda_d);
}
}  // namespace

TEST(Crushing, IsotropicCompressionNeverDamages) {
  for (DamageDriver driver : {DamageDriver::plastic, DamageDriver::total, DamageDriver::gated}) {
    ModelOptions o;
    o.driver = driver;
    o.strain_reference = StrainReference::initial;  // stress_free would add εᵉ0, also isotropic
    const Parameters p = preset_or_die("bentheim");
    State s = initial_state(p, -250e6);
    for (int i = 1; i <= 100; ++i) s = local_step(p, o, s, -0.0005 * i * Tensor2::Identity()).state;
    EXPECT_TRUE(s.plastic);
    EXPECT_EQ(s.damage, 0.0) << to_string(driver);
  }
}

TEST(Crushing, PreconsolidationIdentityAlongPlaneStrainTuffeau) {
  // Strain-driven plane strain (ε_xx = −0.3 ε_yy, ε_zz = 0) at σ_c = −4 MPa, every reading.
  const Parameters p = preset_or_die("tuffeau");
  for (DamageDriver driver : {DamageDriver::plastic, DamageDriver::total, DamageDriver::gated}) {
    for (StressForm form : {StressForm::secant, StressForm::incremental}) {
      ModelOptions o;
      o.driver = driver;
      o.stress_form = form;
      State s = initial_state(p, -4e6);
      double worst = 0.0;
      for (int i = 1; i <= 600; ++i) {
        const Update u = local_step(p, o, s, diag(0.3, -1.0, 0.0) * (5e-5 * i));
        ASSERT_EQ(u.status, UpdateStatus::ok);
        s = u.state;
        worst = std::max(worst, std::abs(s.pc - pc_closed_form(p, o, s)) / std::abs(s.pc));
      }
      EXPECT_LT(worst, 1e-13) << to_string(driver) << " " << to_string(form);
      EXPECT_GT(s.damage, 0.5) << to_string(driver) << " " << to_string(form);
    }
  }
}
