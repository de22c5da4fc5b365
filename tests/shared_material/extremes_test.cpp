// The numerical extremes (foundation issue): huge and tiny increments, θ at its bounds, k̄ = 0,
// κ0 tiny, p and p_c near zero. Each gives a finite answer or reports failure, never NaN.
#include <gtest/gtest.h>

#include "crushband/material/bifurcation.hpp"
#include "crushband/material/cam_clay.hpp"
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
  return {diag(0.3, -1, 0), -Tensor2::Identity() / 3.0, Tensor2::Identity() / 3.0, shear, diag(1, 0, 0)};
}

// Every reading, every direction, increments 1e-9 … 5e-2: the update either succeeds with
// finite values and (if plastic) F = 0, or reports non-convergence.
void sweep(const Parameters& p, double confining, const char* label) {
  for (DamageDriver driver : {DamageDriver::plastic, DamageDriver::total, DamageDriver::gated}) {
    ModelOptions o;
    o.driver = driver;
    for (const Tensor2& dir : directions()) {
      for (double size = 1e-9; size <= 5.1e-2; size *= 10.0) {
        const double magnitude = std::min(size, 5e-2);
        const State s0 = initial_state(p, confining);
        const Update u = local_step(p, o, s0, magnitude * dir, true);
        if (u.status != UpdateStatus::ok) continue;  // reported to the caller: allowed
        EXPECT_TRUE(finite(u)) << label << " " << to_string(driver) << " size " << magnitude;
        if (u.state.plastic) {
          EXPECT_LE(std::abs(yield_function(p, u.state.stress, u.state.pc)), 1e-10 * u.state.pc * u.state.pc)
              << label << " size " << magnitude;
        }
        EXPECT_TRUE(std::isfinite(bifurcation_minimum(p, o, u.state).ratio) || u.state.damage == 1.0) << label;
      }
    }
  }
}
}  // namespace

TEST(Extremes, IncrementsFromOneNanoToFivePercentInOneStep) {
  for (const char* name : {"bentheim", "berea", "tuffeau"}) {
    const Parameters p = preset_or_die(name);
    sweep(p, 0.5 * p.pc0, name);
  }
}

TEST(Extremes, GradingIndexAndResidualDegradationAtTheirBounds) {
  Parameters p = preset_or_die("tuffeau");
  p.theta = 0.0;  // damage then changes nothing in the stiffness
  sweep(p, -2.5e6, "theta = 0");
  p.theta = 1.0;
  p.kbar = 0.0;   // a fully crushed point carries no stress: f(1) = 0
  sweep(p, -2.5e6, "theta = 1, kbar = 0");
  ModelOptions o;
  o.driver = DamageDriver::total;
  const Update u = local_step(p, o, initial_state(p, -2.5e6), diag(0.3, -1, 0) * 0.5);
  ASSERT_EQ(u.status, UpdateStatus::ok);
  EXPECT_GT(u.state.damage, 0.999999);
  EXPECT_LT(u.state.stress.norm(), 1e-5 * 2.5e6);  // stress ∝ f(d) → 0 without NaN
  p.theta = 1.0 - 1e-12;
  sweep(p, -2.5e6, "theta -> 1");
}

TEST(Extremes, TinyDamageThreshold) {
  Parameters p = preset_or_die("bentheim");
  p.kappa0 = 1e-14;  // damage from the first strain increment on
  sweep(p, -100e6, "kappa0 tiny");
}

TEST(Extremes, PressureAndPreconsolidationNearZero) {
  Parameters p = preset_or_die("tuffeau");
  sweep(p, 0.0, "p = 0 (no confinement)");
  sweep(p, -1.0, "p = -1 Pa");
  p.pc0 = -1.0;  // a surface 1 Pa wide: every loading step is plastic
  sweep(p, -0.5, "pc0 = -1 Pa");
}

TEST(Extremes, NonFiniteInputIsReportedNotPropagated) {
  const Parameters p = preset_or_die("tuffeau");
  const State s0 = initial_state(p, -2.5e6);
  Tensor2 bad = diag(1e-3, -2e-3, 0);
  bad(0, 0) = std::nan("");
  EXPECT_EQ(update(p, ModelOptions{}, s0, bad, 0.0, true).status, UpdateStatus::invalid_input);
  EXPECT_EQ(update(p, ModelOptions{}, s0, diag(1e-3, -2e-3, 0), INFINITY, true).status, UpdateStatus::invalid_input);
}
