// The numerical extremes (foundation issue): huge and tiny increments, θ at its bounds, k̄ = 0,
// κ0 tiny, p and p_c near zero, along paths that yield and damage. Every update succeeds (failures are
// counted and must be zero) with finite values, on the surface when plastic, and monotone history.
#include <gtest/gtest.h>

#include <string>

#include "crushband/material/bifurcation.hpp"
#include "crushband/material/cam_clay.hpp"
#include "crushband/material/damage.hpp"
#include "test_support.hpp"

using namespace crushband::material;
using namespace crushband::material::testing;

namespace {
bool finite(const Update& u) {
  const State& s = u.state;
  return s.stress.allFinite() && s.elastic_strain.allFinite() && std::isfinite(s.pc) && std::isfinite(s.damage) &&
         std::isfinite(s.kappa) && u.tangent.allFinite() && u.dstress_dnonlocal.allFinite();
}

std::vector<Tensor2> directions() {
  Tensor2 shear = Tensor2::Zero();
  shear(0, 1) = shear(1, 0) = 1.0;
  // plane-strain compression (onto the cap at high σ_c, the dry side at low), dilatant plane
  // strain, isotropic compression and extension, pure shear, uniaxial extension
  return {diag(0.3, -1, 0), diag(1.5, -1, 0), -Tensor2::Identity() / 3.0, Tensor2::Identity() / 3.0, shear,
          diag(1, 0, 0)};
}

struct Tally {
  int updates = 0, failures = 0, plastic = 0, damaging = 0, crushed = 0;
};

// f(d) = 0: the point carries no stress, σ = 0 lies on the yield surface, no step can be plastic.
bool crushed(const Parameters& p, const ModelOptions& o, const State& s) {
  return stiffness_factor(p, o.degradation, s.damage) == 0.0;
}

// One update from s_n, checked: finite; on the surface if plastic; d in [0, 1] and κ, d never
// decreasing; p_c following its integrated law ln(p_c/p_c,n) = −ϑΔε_v^p + Δg/λ_d, so |p_c| grows
// only by plastic compaction and shrinks by dilation or crushing (docs/model.md §1–2).
bool checked_step(const Parameters& p, const ModelOptions& o, State& s, const Tensor2& e, Tally& t,
                  const std::string& label) {
  const Update u = local_step(p, o, s, e, true);
  ++t.updates;
  if (u.status != UpdateStatus::ok) {
    ++t.failures;
    ADD_FAILURE() << label << ": update failed from p = " << mean(s.stress) << ", p_c = " << s.pc;
    return false;
  }
  const State& n = u.state;
  EXPECT_TRUE(finite(u)) << label;
  // Newton stops at |F| ≤ 1e-14 p_c*²; the stress assembly adds rounding.
  if (n.plastic) {
    EXPECT_LE(std::abs(yield_function(p, n.stress, n.pc)), 1e-10 * n.pc * n.pc) << label;
  }
  EXPECT_TRUE(n.damage >= s.damage && n.damage <= 1.0 && n.kappa >= s.kappa) << label;
  const double law = -hardening_coefficient(p) * (n.plastic_volumetric_strain - s.plastic_volumetric_strain) +
                     (degradation(p, o.degradation, n.damage) - degradation(p, o.degradation, s.damage)) / p.lambda_d;
  // The law's terms are O(1) at most; the exponentials and the ε_v^p sums round at ~1e-15.
  EXPECT_NEAR(std::log(n.pc / s.pc), law, 1e-12 * (1.0 + std::abs(law))) << label;
  t.plastic += n.plastic;
  t.damaging += n.damage_growing;
  t.crushed += crushed(p, o, n);
  s = n;
  return true;
}

// Every reading, every direction, from σ_c = each of `confinings`: a preload of 4 % in 20 steps
// (onto the cap or the dry side, with damage), then from that state 10 steps each of 1e-9 …
// 5e-2. Every update must succeed and pass checked_step; returns the counts.
Tally sweep(const Parameters& p, std::initializer_list<double> confinings, const char* label) {
  Tally t;
  for (DamageDriver driver : {DamageDriver::plastic, DamageDriver::total, DamageDriver::gated}) {
    ModelOptions o;
    o.driver = driver;
    for (const Tensor2& dir : directions()) {
      for (double confining : confinings) {
        const std::string where = std::string(label) + " " + std::string(to_string(driver)) + " σ_c " +
                                  std::to_string(confining);
        State preloaded = initial_state(p, confining);
        bool ok = true;
        for (int i = 1; i <= 20 && ok; ++i)
          ok = checked_step(p, o, preloaded, preloaded.strain + 2e-3 * dir, t, where + " preload");
        for (double size : {1e-9, 1e-6, 1e-4, 1e-3, 1e-2, 5e-2}) {
          State s = preloaded;
          for (int i = 1; i <= 10 && ok; ++i)
            ok = checked_step(p, o, s, s.strain + size * dir, t, where + " size " + std::to_string(size));
          // Where f(d) = 0 (θ = 1, k̄ = 0 and 1 − d < 1e-8) Aᵉ = 0 and det A/det Aᵉ is 0/0.
          EXPECT_TRUE(std::isfinite(bifurcation_minimum(p, o, s).ratio) || crushed(p, o, s)) << where;
        }
      }
    }
  }
  std::printf("%s: %d updates, %d failed, %d plastic, %d damaging, %d with f(d) = 0\n", label, t.updates,
              t.failures, t.plastic, t.damaging, t.crushed);
  EXPECT_EQ(t.failures, 0) << label;
  return t;
}

// Most updates of a sweep load a yielded state further: at least half of those that still carry
// stress must be plastic.
void expect_mostly_plastic(const Tally& t, const char* label) {
  EXPECT_GT(2 * t.plastic, t.updates - t.crushed) << label;
  EXPECT_GT(t.damaging, 0) << label;
}
}  // namespace

TEST(Extremes, IncrementsFromOneNanoToFivePercent) {
  for (const char* name : {"bentheim", "berea", "tuffeau"}) {
    const Parameters p = preset_or_die(name);
    // the dry side, the middle and the cap of the initial surface
    expect_mostly_plastic(sweep(p, {0.1 * p.pc0, 0.5 * p.pc0, 0.9 * p.pc0}, name), name);
  }
}

TEST(Extremes, GradingIndexAndResidualDegradationAtTheirBounds) {
  Parameters p = preset_or_die("tuffeau");
  p.theta = 0.0;  // damage then changes nothing in the stiffness
  expect_mostly_plastic(sweep(p, {-1e6, -2.5e6, -6e6}, "theta = 0"), "theta = 0");
  p.theta = 1.0;
  p.kbar = 0.0;   // a fully crushed point carries no stress: f(1) = 0
  expect_mostly_plastic(sweep(p, {-1e6, -2.5e6, -6e6}, "theta = 1, kbar = 0"), "theta = 1, kbar = 0");
  ModelOptions o;
  o.driver = DamageDriver::total;
  const Update u = local_step(p, o, initial_state(p, -2.5e6), diag(0.3, -1, 0) * 0.5);
  ASSERT_EQ(u.status, UpdateStatus::ok);
  EXPECT_GT(u.state.damage, 0.999999);
  EXPECT_LT(u.state.stress.norm(), 1e-5 * 2.5e6);  // stress ∝ f(d) → 0 without NaN
  p.theta = 1.0 - 1e-12;
  expect_mostly_plastic(sweep(p, {-1e6, -2.5e6, -6e6}, "theta -> 1"), "theta -> 1");
}

TEST(Extremes, TinyDamageThreshold) {
  Parameters p = preset_or_die("bentheim");
  p.kappa0 = 1e-14;  // damage from the first strain increment on
  expect_mostly_plastic(sweep(p, {-100e6, -380e6}, "kappa0 tiny"), "kappa0 tiny");
}

TEST(Extremes, PressureAndPreconsolidationNearZero) {
  Parameters p = preset_or_die("tuffeau");
  expect_mostly_plastic(sweep(p, {0.0, -1.0}, "p = 0 and p = -1 Pa"), "p near 0");
  p.pc0 = -1.0;  // a surface 1 Pa wide: every loading step is plastic
  expect_mostly_plastic(sweep(p, {-0.1, -0.5, -0.9}, "pc0 = -1 Pa"), "pc0 = -1 Pa");
}

TEST(Extremes, NonFiniteInputIsReportedNotPropagated) {
  const Parameters p = preset_or_die("tuffeau");
  const State s0 = initial_state(p, -2.5e6);
  Tensor2 bad = diag(1e-3, -2e-3, 0);
  bad(0, 0) = std::nan("");
  EXPECT_EQ(update(p, ModelOptions{}, s0, bad, 0.0, true).status, UpdateStatus::invalid_input);
  EXPECT_EQ(update(p, ModelOptions{}, s0, diag(1e-3, -2e-3, 0), INFINITY, true).status, UpdateStatus::invalid_input);
}
