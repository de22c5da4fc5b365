// Damage law, de Vree equivalent strain, degradation and stiffness factor (docs/model.md §1).
#include <gtest/gtest.h>

#include <cmath>

#include "crushband/material/damage.hpp"
#include "test_support.hpp"

using namespace crushband::material;
using namespace crushband::material::testing;

TEST(Damage, ZeroUpToThresholdAndHandValues) {
  const Parameters p = preset_or_die("bentheim");
  EXPECT_EQ(damage(p, 0.0), 0.0);
  EXPECT_EQ(damage(p, p.kappa0), 0.0);
  // a = 1: d = 1 − (κ0/κ)·exp(−b(κ − κ0)); at κ = 2κ0, b = 380, κ0 = 1.2e-4:
  EXPECT_NEAR(damage(p, 2.4e-4), 1.0 - 0.5 * std::exp(-380.0 * 1.2e-4), 1e-15);
  Parameters lin = p;
  lin.a = 0.0;  // Peerlings' "perfect" damage d = 1 − κ0/κ
  EXPECT_NEAR(damage(lin, 4.0 * p.kappa0), 0.75, 1e-15);
}

TEST(Damage, SlopeMatchesCentralDifferenceAndNeverDecreases) {
  for (const char* name : {"bentheim", "berea", "tuffeau"}) {
    const Parameters p = preset_or_die(name);
    double previous = 0.0;
    for (double kappa = 1.01 * p.kappa0; kappa < 50 * p.kappa0; kappa *= 1.3) {
      const double h = 1e-6 * kappa;
      const double fd = (damage(p, kappa + h) - damage(p, kappa - h)) / (2 * h);
      EXPECT_NEAR(damage_slope(p, kappa), fd, 1e-6 * std::abs(fd)) << name << " κ=" << kappa;
      EXPECT_GE(damage(p, kappa), previous);
      previous = damage(p, kappa);
    }
    // docs/model.md §9: dd/dκ at κ0⁺ is 1/κ0 + a·b.
    EXPECT_NEAR(damage_slope(p, p.kappa0 * (1 + 1e-12)), 1.0 / p.kappa0 + p.a * p.b, 1e-6 / p.kappa0);
  }
}

TEST(EquivalentStrain, IsotropicCompressionGivesZero) {
  for (const char* name : {"bentheim", "berea", "tuffeau"}) {
    const Parameters p = preset_or_die(name);
    for (double e : {1e-9, 1e-4, 1e-2, 0.3}) {
      // Rounding of A·I1 + √(B²I1²)/(2k) is ~1e-16·|I1|; the clamp keeps it ≥ 0.
      const double eq = equivalent_strain(p, -e * Tensor2::Identity());
      EXPECT_GE(eq, 0.0);
      EXPECT_LE(eq, 1e-15 * e) << name;
    }
  }
}

TEST(EquivalentStrain, HandComputedValues) {
  Parameters p = preset_or_die("bentheim");  // k = 10, ν = 0.27
  // Pure shear ε_xy = γ: I1 = 0, J2 = 6γ², ε_eq = √(2k/(1+ν)²·6γ²)/(2k) = γ·√(3/k)/(1+ν).
  Tensor2 shear = Tensor2::Zero();
  shear(0, 1) = shear(1, 0) = 1e-3;
  EXPECT_NEAR(equivalent_strain(p, shear), 1e-3 * std::sqrt(0.3) / 1.27, 1e-18);
  // Uniaxial ε_xx = e: I1 = e, J2 = 2e²; A = 9/(20·0.46), B = 9/0.46, C = 20/1.27².
  const double e = 2e-3, A = 9.0 / 9.2, B = 9.0 / 0.46, C = 20.0 / (1.27 * 1.27);
  EXPECT_NEAR(equivalent_strain(p, diag(e, 0, 0)), A * e + std::sqrt(B * B * e * e + 2 * C * e * e) / 20.0, 1e-17);
  // k = 1, ν = 0: de Vree reduces to |ε| for uniaxial strain (Peerlings' bar).
  p.k = 1.0;
  p.nu = 0.0;
  EXPECT_NEAR(equivalent_strain(p, diag(-3e-3, 0, 0)), 3e-3, 1e-18);
  EXPECT_NEAR(equivalent_strain(p, diag(5e-4, 0, 0)), 5e-4, 1e-18);
}

TEST(EquivalentStrain, GradientMatchesCentralDifference) {
  const Parameters p = preset_or_die("tuffeau");
  Tensor2 e;
  e << 1e-3, 4e-4, -2e-4, 4e-4, -3e-3, 1e-4, -2e-4, 1e-4, 5e-4;
  const Mandel g = to_mandel(equivalent_strain_gradient(p, e));
  const Mandel em = to_mandel(e);
  for (int a = 0; a < 6; ++a) {
    Mandel d = Mandel::Zero();
    d(a) = 1e-8;
    const double fd = (equivalent_strain(p, from_mandel(em + d)) - equivalent_strain(p, from_mandel(em - d))) / 2e-8;
    EXPECT_NEAR(g(a), fd, 1e-7 * g.norm()) << a;
  }
}

TEST(Degradation, QuadraticAndLinearForms) {
  Parameters p = preset_or_die("bentheim");
  p.kbar = 1e-3;
  EXPECT_DOUBLE_EQ(degradation(p, Degradation::quadratic, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(degradation(p, Degradation::quadratic, 1.0), 1e-3);
  EXPECT_DOUBLE_EQ(degradation(p, Degradation::quadratic, 0.5), 0.999 * 0.25 + 1e-3);
  EXPECT_DOUBLE_EQ(degradation(p, Degradation::linear, 0.5), 0.999 * 0.5 + 1e-3);
  EXPECT_DOUBLE_EQ(degradation_slope(p, Degradation::quadratic, 0.5), -0.999);
  // Stiffness factor f = 1 − θ(1 − g): a crushed rock keeps 1 − θ(1 − k̄) of its stiffness.
  EXPECT_DOUBLE_EQ(stiffness_factor(p, Degradation::quadratic, 0.0), 1.0);
  EXPECT_NEAR(stiffness_factor(p, Degradation::quadratic, 1.0), 1.0 - 0.88 * 0.999, 1e-15);
  for (double d : {0.1, 0.5, 0.9}) {
    const double fd = (stiffness_factor(p, Degradation::quadratic, d + 1e-7) -
                       stiffness_factor(p, Degradation::quadratic, d - 1e-7)) / 2e-7;
    EXPECT_NEAR(stiffness_factor_slope(p, Degradation::quadratic, d), fd, 1e-8);
  }
}
