// The damage driver's ε_eq after an update and its analytic derivatives ∂/∂ε_n+1 and ∂/∂ε̄,
// against central finite differences of the whole update (docs/model.md §1, §5).
#include <gtest/gtest.h>

#include "crushband/material/damage.hpp"
#include "test_support.hpp"

using namespace crushband::material;
using namespace crushband::material::testing;

namespace {

struct DriverCase {
  const char* label;
  ModelOptions options;
  double confining;
  Tensor2 pre;  // strain reached in 20 local steps before the tested step
  bool damage_grows;
};

// Relative error of the analytic derivatives against central differences at ε = pre + step and
// ε̄ above κ_n (damage grows) or below it (damage held).
void check_driver_derivatives(const Parameters& p, const DriverCase& c) {
  const State s = preloaded(p, c.options, c.confining, c.pre);
  Tensor2 strain = c.pre + diag(2e-5, -6e-5, 0.0);
  strain(0, 1) = strain(1, 0) = 1e-5;
  const double nonlocal = c.damage_grows ? 1.02 * s.kappa + 1e-6 : 0.5 * s.kappa;
  const auto eq_at = [&](const Tensor2& e, double nl, bool tangent) {
    const Update u = update(p, c.options, s, e, nl, tangent);
    EXPECT_EQ(u.status, UpdateStatus::ok) << c.label;
    return equivalent_strain_after_update(p, c.options, s, u);
  };
  const DrivingStrain eq = eq_at(strain, nonlocal, true);
  ASSERT_TRUE(update(p, c.options, s, strain, nonlocal, false).state.plastic) << c.label;
  Mandel fd;
  const double h = 1e-7;
  const Mandel em = to_mandel(strain);
  for (int a = 0; a < 6; ++a) {
    Mandel d = Mandel::Zero();
    d(a) = h;
    fd(a) = (eq_at(from_mandel(em + d), nonlocal, false).value - eq_at(from_mandel(em - d), nonlocal, false).value) /
            (2 * h);
  }
  const double hn = 1e-7 * nonlocal;
  const double fd_nonlocal = (eq_at(strain, nonlocal + hn, false).value - eq_at(strain, nonlocal - hn, false).value) /
                             (2 * hn);
  // Central differences with h = 1e-7 resolve these slopes to ~1e-8 (the return mapping converges
  // to |F| ≤ 1e-14 p_c²); 1e-6 leaves a margin and is the tangent tests' bound.
  EXPECT_GT(fd.norm(), 1e-2) << c.label;  // εᵖ_n+1 moves with ε in a plastic step (0.04–0.05 on the cap)
  EXPECT_LT((eq.dstrain - fd).norm() / fd.norm(), 1e-6) << c.label;
  if (c.damage_grows) {
    EXPECT_GT(std::abs(fd_nonlocal), 1e-3) << c.label;  // damage softens the point: εᵖ moves with ε̄
    EXPECT_LT(std::abs(eq.dnonlocal - fd_nonlocal) / std::abs(fd_nonlocal), 1e-6) << c.label;
  } else {
    EXPECT_EQ(eq.dnonlocal, 0.0) << c.label;
    EXPECT_EQ(fd_nonlocal, 0.0) << c.label;
  }
}

}  // namespace

TEST(DriverDerivatives, ImplicitPlasticDriverDerivativesMatchCentralDifferences) {
  Parameters p = preset_or_die("tuffeau");
  p.theta = 0.2;  // a damaging step stays plastic under the secant form
  const Tensor2 cap = diag(0.003, -0.009, 0.0), dry = diag(0.003, -0.008, 0.0);
  const std::vector<DriverCase> cases{
      {"cap, damage grows (secant)", options_with(DamageDriver::plastic, StressForm::secant), -4e6, cap, true},
      {"cap, damage held (secant)", options_with(DamageDriver::plastic, StressForm::secant), -4e6, cap, false},
      {"cap, damage grows (incremental)", options_with(DamageDriver::plastic, StressForm::incremental), -4e6, cap, true},
      {"dry side, damage grows (secant)", options_with(DamageDriver::plastic, StressForm::secant), -1e6, dry, true},
  };
  for (const DriverCase& c : cases) check_driver_derivatives(p, c);
}

TEST(DriverDerivatives, TotalDriverReadsTheStrainOnEitherSideOfTheUpdate) {
  const Parameters p = preset_or_die("tuffeau");
  const ModelOptions o = options_with(DamageDriver::total, StressForm::secant);
  const State s = initial_state(p, -4e6);
  const Tensor2 strain = diag(0.001, -0.004, 0.0);
  const Update u = update(p, o, s, strain, 0.0, true);
  const DrivingStrain before = equivalent_strain_before_update(p, o, s, strain);
  const DrivingStrain after = equivalent_strain_after_update(p, o, s, u);
  const Tensor2 driving = strain + s.initial_elastic_strain;  // stress_free reference
  EXPECT_EQ(before.value, equivalent_strain(p, driving));
  EXPECT_EQ(after.value, before.value);
  EXPECT_EQ((before.dstrain - to_mandel(equivalent_strain_gradient(p, driving))).norm(), 0.0);
  EXPECT_EQ(after.dnonlocal, 0.0);
}
