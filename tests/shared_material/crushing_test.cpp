// Grain crushing coupled to hardening (docs/model.md §1–2): isotropic compression does not damage;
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

namespace {
// ε_yy at which d first exceeds 0 along a strain-driven plane-strain path (ε_xx = −0.3 ε_yy).
double onset_strain(const Parameters& p, const ModelOptions& o, double confining) {
  State s = initial_state(p, confining);
  for (int i = 1; i <= 4000; ++i) {
    const double eyy = -5e-6 * i;
    s = local_step(p, o, s, diag(-0.3 * eyy, eyy, 0.0)).state;
    if (s.damage > 0.0) return eyy;
  }
  return 0.0;
}
}  // namespace

TEST(Readings, StressFreeReferenceDelaysOnsetWithConfinementAndInitialDoesNot) {
  // docs/model.md §1/§9: J2 is the same under both references, I1 is not; from the pre-stressed state
  // the onset ignores σ_c, from the stress-free state confinement delays it.
  const Parameters p = preset_or_die("tuffeau");
  ModelOptions initial, stress_free;
  initial.driver = stress_free.driver = DamageDriver::total;
  initial.strain_reference = StrainReference::initial;
  stress_free.strain_reference = StrainReference::stress_free;
  const double i1 = onset_strain(p, initial, -1e6), i4 = onset_strain(p, initial, -4e6);
  const double s1 = onset_strain(p, stress_free, -1e6), s4 = onset_strain(p, stress_free, -4e6);
  std::printf("onset eps_yy: initial %.4f%% / %.4f%%, stress_free %.4f%% / %.4f%% (sigma_c = -1 / -4 MPa)\n",
              100 * i1, 100 * i4, 100 * s1, 100 * s4);
  ASSERT_LT(i1, 0.0);
  EXPECT_NEAR(i1, i4, 5e-6);  // the same step
  EXPECT_LT(s1, i1);          // later (more negative) than from the pre-stressed state
  EXPECT_LT(s4, s1);          // and later still at higher confinement
}

TEST(Readings, GatedDamageGrowsOnlyInPlasticSteps) {
  const Parameters p = preset_or_die("tuffeau");
  ModelOptions gated, total;
  gated.driver = DamageDriver::gated;
  total.driver = DamageDriver::total;
  // From the pre-stressed state ε_eq passes κ0 well before yield (0.18 % against ≈ 0.5 %).
  gated.strain_reference = total.strain_reference = StrainReference::initial;
  State g = initial_state(p, -4e6), t = g;
  bool total_damaged_first = false;
  for (int i = 1; i <= 2000; ++i) {
    const Tensor2 e = diag(1.5e-6 * i, -5e-6 * i, 0.0);
    const State before = g;
    g = local_step(p, gated, g, e).state;
    t = local_step(p, total, t, e).state;
    if (g.kappa > before.kappa) {
      // the gate: the trial at d_n lay outside the yield surface
      const Update trial_at_dn = update(p, mcc_only(), before, e, 0.0, false);
      EXPECT_TRUE(trial_at_dn.state.plastic) << "step " << i;
    }
    if (t.damage > 0.0 && g.damage == 0.0) total_damaged_first = true;
  }
  EXPECT_TRUE(total_damaged_first);  // the readings differ on this path
  EXPECT_GT(g.damage, 0.0);
}
