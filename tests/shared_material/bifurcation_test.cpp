// Acoustic tensor and det A/det Aᵉ over the band angle β (docs/model.md §6, §9).
#include <gtest/gtest.h>

#include <numbers>

#include "crushband/material/bifurcation.hpp"
#include "crushband/material/cam_clay.hpp"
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

TEST(Bifurcation, MirrorSymmetryMapsShearStressToMinusShearStressAndBetaToMinusBeta) {
  // The reflection x → −x maps σ_xy to −σ_xy and n(β) = (−sin β, cos β) to n(−β), so the scan of
  // the mirrored path at β equals the scan of the original at −β. The mirrored inputs differ by
  // signs only (exact in floating point); what is left is the rounding of the β grid and of the
  // determinants: 1e-10 relative.
  const Parameters p = preset_or_die("tuffeau");
  Tensor2 strain = diag(0.003, -0.009, 0);
  strain(0, 1) = strain(1, 0) = 0.002;
  const Tensor2 mirror = diag(-1, 1, 1);
  const State s = along(p, mcc_only(), -2.5e6, strain, 30);
  const State m = along(p, mcc_only(), -2.5e6, mirror * strain * mirror, 30);
  ASSERT_TRUE(s.plastic);
  ASSERT_GT(std::abs(s.stress(0, 1)), 1e-2 * std::abs(mean(s.stress)));
  const auto scan = bifurcation_scan(p, mcc_only(), s, 181), mirrored = bifurcation_scan(p, mcc_only(), m, 181);
  double asymmetry = 0.0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const auto& at_minus_beta = mirrored[scan.size() - 1 - i];
    EXPECT_NEAR(scan[i].beta, -at_minus_beta.beta, 1e-14);
    EXPECT_NEAR(scan[i].ratio, at_minus_beta.ratio, 1e-10 * std::max(1.0, std::abs(scan[i].ratio)));
    asymmetry = std::max(asymmetry, std::abs(scan[i].ratio - scan[scan.size() - 1 - i].ratio));
  }
  EXPECT_GT(asymmetry, 1e-2);  // with σ_xy ≠ 0 the scan itself is not even in β
}

namespace {
// Associative MCC without damage: C = Cᵉ − T⊗T/χ with T = Cᵉ:F and χ = F:Cᵉ:F + H. Then
// A = Aᵉ − a⊗a/χ with a = T·n, and det A/det Aᵉ = 1 − a·Aᵉ⁻¹·a/χ, where Aᵉ = μ1 + (λ + μ)n⊗n and
// Aᵉ⁻¹ = (1 − ξ n⊗n)/μ, ξ = (λ + μ)/(λ + 2μ) = 1/(2(1 − ν)). For χ > 0 the minimum over β is the
// maximum of μ·a·Aᵉ⁻¹·a = |T·n|² − ξ(n·T·n)². With n in the plane and T1, T2 the in-plane principal
// values of T (the plane states here carry no xz, yz shear), at angle β − ψ from the principal
// axis of T2 (ψ: that axis' angle from y) and s = sin²(β − ψ):
//   μ·a·Aᵉ⁻¹·a = T1²s + T2²(1 − s) − ξ(T2 + (T1 − T2)s)²,
// a concave quadratic in s, stationary where T2 + (T1 − T2)s = (T1 + T2)/(2ξ) = (1 − ν)(T1 + T2):
//   s* = ((1 − ν)T1 − νT2)/(T1 − T2),
// so the minima are at β = ψ ± asin√s* for 0 < s* < 1, and at β = ψ (s* ≤ 0) or ψ + 90° (s* ≥ 1).
// (The plane-strain form of Rudnicki & Rice's critical angle, Ottosen & Runesson 1991.)
struct CriticalAngle {
  double psi;       // angle of T2's principal axis from y, counter-clockwise
  double s_star;    // sin²(β − ψ) at the minimum, unclamped
  double chi;       // F:Cᵉ:F + H
};

CriticalAngle critical_angle(const Parameters& p, const State& s) {
  const Tangent ce = isotropic_elasticity(bulk_modulus(p), shear_modulus(p));
  const Mandel F = to_mandel(flow_direction(p, s.stress, s.pc));
  const Tensor2 t = from_mandel(ce * F);
  // T2 the in-plane principal value along (−sin ψ, cos ψ): the more compressive one here.
  const double psi = 0.5 * std::atan2(2.0 * t(0, 1), t(0, 0) - t(1, 1));
  const double c = std::cos(psi), sn = std::sin(psi);
  const double t1 = c * c * t(0, 0) + 2 * c * sn * t(0, 1) + sn * sn * t(1, 1);
  const double t2 = sn * sn * t(0, 0) - 2 * c * sn * t(0, 1) + c * c * t(1, 1);
  return {psi, ((1.0 - p.nu) * t1 - p.nu * t2) / (t1 - t2), F.dot(ce * F) + plastic_modulus(p, s.stress, s.pc)};
}

double ratio_at(const Parameters& p, const State& s, double beta) {
  const Tangent ce = isotropic_elasticity(bulk_modulus(p), shear_modulus(p));
  const Tangent c = continuum_tangent(p, mcc_only(), s);
  return acoustic_tensor(c, beta).determinant() / acoustic_tensor(ce, beta).determinant();
}

Tensor2 rotated_about_z(const Tensor2& t, double angle) {
  const Tensor2 q = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return q * t * q.transpose();
}

// The golden-section refinement resolves β to ~√ε of the ratio's curvature scale (~1e-7 rad);
// 0.01° is two orders above that and far below the 0.5° scan step.
constexpr double angle_tolerance = 0.01 * std::numbers::pi / 180.0;
}  // namespace

TEST(Bifurcation, CapMinimumIsAHorizontalBandAndTurnsWithTheMajorCompression) {
  // Tuffeau near the cap's tip: σ_c = −5 MPa, plane-strain compression ε = (−0.3, −1, 0)·1 %
  // (p ≈ 0.9 p_c, s* ≈ −0.43 < 0), y the axis of major compression: a horizontal band, β = 0.
  // The same path rotated by ψ about z gives σ_xy = sin ψ cos ψ (σ_xx − σ_yy), of the sign of ψ,
  // and puts the major compression along (−sin ψ, cos ψ) = n(ψ): the band turns to β = ψ, read
  // here from the state's stress as ψ = ½ atan2(2T_xy, T_xx − T_yy).
  const Parameters p = preset_or_die("tuffeau");
  for (double psi : {0.0, 0.3, -0.3}) {
    const State s = along(p, mcc_only(), -5e6, rotated_about_z(diag(-0.003, -0.01, 0), psi), 50);
    ASSERT_TRUE(s.plastic);
    ASSERT_LT(mean(s.stress), 0.8 * s.pc) << "well on the compaction side of p_c/2";
    const CriticalAngle k = critical_angle(p, s);
    ASSERT_GT(k.chi, 0.0);
    ASSERT_LT(k.s_star, 0.0) << "the closed form puts the normal along the major compression";
    ASSERT_NEAR(k.psi, psi, 1e-9);
    if (psi != 0.0) {
      EXPECT_GT(s.stress(0, 1) * psi, 0.0);
    }
    const BifurcationSample min = bifurcation_minimum(p, mcc_only(), s);
    std::printf("cap, psi = %+.1f: beta_min = %+.4f deg (expected %+.4f), ratio %.4f\n", psi,
                min.beta * 180 / std::numbers::pi, k.psi * 180 / std::numbers::pi, min.ratio);
    EXPECT_NEAR(min.beta, k.psi, angle_tolerance);
  }
}

TEST(Bifurcation, MinimumAtTheClosedFormCriticalAngle) {
  // States with 0 < s* < 1, minima at ψ ± asin√s*: the dry side (σ_c = −1 MPa, dilatant plane
  // strain as in DrySideLosesEllipticity..., p > p_c/2), the same path rotated by 0.2 rad, and the
  // cap under plane-strain compression with lateral extension (shear-enhanced compaction).
  // bifurcation_minimum reports one minimum (β ≥ 0 of a mirror pair); the other is as deep.
  struct Case {
    const char* label;
    double confining, psi;
    Tensor2 strain;
  };
  const Parameters p = preset_or_die("tuffeau");
  for (const Case& c : {Case{"dry side", -1e6, 0.0, diag(0.015, -0.01, 0)},
                        Case{"dry side, rotated", -1e6, 0.2, diag(0.015, -0.01, 0)},
                        Case{"cap, lateral extension", -5e6, 0.0, diag(0.003, -0.01, 0)}}) {
    const State s = along(p, mcc_only(), c.confining, rotated_about_z(c.strain, c.psi), 100);
    ASSERT_TRUE(s.plastic);
    const CriticalAngle k = critical_angle(p, s);
    ASSERT_GT(k.chi, 0.0);
    ASSERT_GT(k.s_star, 0.0);
    ASSERT_LT(k.s_star, 1.0);
    const double half = std::asin(std::sqrt(k.s_star));
    const BifurcationSample min = bifurcation_minimum(p, mcc_only(), s);
    std::printf("%s (p/p_c = %.2f): beta_min = %+.4f deg, closed form %+.4f / %+.4f deg\n", c.label,
                mean(s.stress) / s.pc, min.beta * 180 / std::numbers::pi, (k.psi + half) * 180 / std::numbers::pi,
                (k.psi - half) * 180 / std::numbers::pi);
    const bool upper = std::abs(min.beta - (k.psi + half)) < std::abs(min.beta - (k.psi - half));
    const double found = upper ? k.psi + half : k.psi - half, other = 2.0 * k.psi - found;
    EXPECT_NEAR(min.beta, found, angle_tolerance) << c.label;
    if (c.psi == 0.0) {
      EXPECT_GE(min.beta, 0.0) << c.label;
    }
    EXPECT_NEAR(ratio_at(p, s, other), min.ratio, 1e-9 * std::abs(min.ratio)) << c.label;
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

TEST(Bifurcation, PlasticDriverOnsetOnTheHardeningCapLosesEllipticityAtOnce) {
  // Why the quasi-static FEM stops at the first damaging step of Tuffeau at −4 MPa (the bonded
  // platen corners reach p ≈ −6.2 MPa, q ≈ 4.8 MPa, p_c ≈ −7.6 MPa, det A/det Aᵉ = +0.18 just
  // before onset, −10 once κ grows): the cap still hardens (H > 0), but dd/dκ at κ0 = 1/κ0 + ab
  // ≈ 5400 makes the rate problem lose ellipticity in the step damage starts. Signs only (Eq. 43).
  const Parameters p = preset_or_die("tuffeau");
  const ModelOptions o;  // plastic driver, secant stress
  State s = initial_state(p, -4e6);
  const Tensor2 rate = diag(-0.2, -1.0, 0.0) * 1e-5;  // compaction with some lateral compression
  for (int i = 1; i <= 2000; ++i) {
    const State before = s;
    const Update u = local_step(p, o, s, rate * i, true);
    s = u.state;
    if (s.damage == 0.0) continue;
    ASSERT_TRUE(before.plastic && s.plastic);
    EXPECT_LT(mean(before.stress), 0.5 * before.pc) << "on the cap";
    EXPECT_GT(plastic_modulus(p, before.stress, before.pc), 0.0) << "hardening";
    const double r_before = bifurcation_minimum(p, o, before).ratio, r = bifurcation_minimum(p, o, s).ratio;
    // At fixed strain the ε̄ equation stays well posed (∂ε_eq/∂ε̄ < 1): the instability is the
    // displacement's, which is what the acoustic tensor measures.
    const double feedback = equivalent_strain_after_update(p, o, before, u).dnonlocal;
    std::printf("plastic-driver onset at step %d (p %.3g, q %.3g, p_c %.3g MPa): det A/det Ae %.3f -> %.3f, "
                "d eps_eq/d ebar %.3f\n",
                i, mean(s.stress) * 1e-6, von_mises(s.stress) * 1e-6, s.pc * 1e-6, r_before, r, feedback);
    EXPECT_GT(r_before, 0.0);
    EXPECT_LT(r, 0.0);
    EXPECT_LT(feedback, 1.0);
    return;
  }
  FAIL() << "no damage along the path";
}
