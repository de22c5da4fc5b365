// Acoustic tensor and det A/det Aᵉ over the band angle β (docs/model.md §6, §9).
#include <gtest/gtest.h>

#include <numbers>

#include "crushband/material/bifurcation.hpp"
#include "crushband/material/damage.hpp"
#include "test_support.hpp"

using namespace crushband::material;
using namespace crushband::material::testing;

namespace {
State along(const Parameters& p, const ModelOptions& o, double confining, const Tensor2& total, int steps) {
  State s = initial_state(p, confining);
  for (int i = 1; i <= steps; ++i) s = local_step(p, o, s, total * double(i) / steps).state;
  return s;
}
}  // namespace

TEST(Bifurcation, ElasticStateGivesRatioOneAtEveryAngle) {
  const Parameters p = preset_or_die("bentheim");
  const State s = along(p, ModelOptions{}, -250e6, diag(1e-4, -4e-4, 0), 4);
  ASSERT_FALSE(s.plastic);
  for (const auto& sample : bifurcation_scan(p, ModelOptions{}, s, 181)) EXPECT_NEAR(sample.ratio, 1.0, 1e-12);
}

TEST(Bifurcation, SymmetricInPlusMinusBeta) {
  const Parameters p = preset_or_die("tuffeau");
  const State s = along(p, mcc_only(), -2.5e6, diag(0.003, -0.009, 0), 30);
  ASSERT_TRUE(s.plastic);
  const auto scan = bifurcation_scan(p, mcc_only(), s, 181);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const auto& mirror = scan[scan.size() - 1 - i];
    EXPECT_NEAR(scan[i].beta, -mirror.beta, 1e-14);
    EXPECT_NEAR(scan[i].ratio, mirror.ratio, 1e-10 * std::max(1.0, std::abs(scan[i].ratio)));
  }
}

TEST(Bifurcation, DrySideLosesEllipticityAndTheCapDoesNot) {
  const Parameters p = preset_or_die("tuffeau");  // p_c0 = −6.7 MPa
  // σ_c = −1 MPa, dilatant plane-strain path (ε_xx = −1.5 ε_yy): yields and stays at p > p_c/2,
  // the softening (dry) side of the ellipse (H < 0).
  const State dry = along(p, mcc_only(), -1e6, diag(0.015, -0.01, 0), 100);
  ASSERT_TRUE(dry.plastic);
  ASSERT_GT(mean(dry.stress), 0.5 * dry.pc);
  EXPECT_LT(bifurcation_minimum(p, mcc_only(), dry).ratio, 0.0);
  // Isotropic compression on the cap hardens: the ratio stays positive.
  const State cap = along(p, mcc_only(), -5e6, -0.02 / 3.0 * Tensor2::Identity(), 50);
  ASSERT_TRUE(cap.plastic);
  EXPECT_GT(bifurcation_minimum(p, mcc_only(), cap).ratio, 0.0);
}

TEST(Bifurcation, DamageOnsetLosesEllipticityAtOnce) {
  // docs/model.md §9: with damage from total strain measured from the pre-stressed state, damage
  // starts before yield and det A/det Aᵉ drops from +1 to below zero in the first damaging step.
  const Parameters p = preset_or_die("tuffeau");
  ModelOptions o;
  o.driver = DamageDriver::total;
  o.strain_reference = StrainReference::initial;
  State s = initial_state(p, -2.5e6);
  const Tensor2 rate = diag(0.25, -1.0, 0.0) * 1e-5;  // near plane-strain compression, 1e-5 a step
  for (int i = 1; i <= 2000; ++i) {
    const State before = s;
    s = local_step(p, o, s, rate * i).state;
    if (s.damage > 0.0) {
      EXPECT_NEAR(bifurcation_minimum(p, o, before).ratio, 1.0, 1e-9) << "elastic, undamaged before";
      const double r = bifurcation_minimum(p, o, s).ratio;
      std::printf("damage onset at step %d: min det A/det Ae = %.3f\n", i, r);
      EXPECT_LT(r, 0.0);
      return;
    }
  }
  FAIL() << "no damage along the path";
}
