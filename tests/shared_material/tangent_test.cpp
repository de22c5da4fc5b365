// Consistent tangent ∂σ/∂ε and ∂σ/∂ε̄ against central finite differences (docs/model.md §2).
#include <gtest/gtest.h>

#include "crushband/material/damage.hpp"
#include "test_support.hpp"

using namespace crushband::material;
using namespace crushband::material::testing;

namespace {

struct Case {
  const char* label;
  const char* rock;
  double theta;  // < 0: the preset's; a low θ keeps a damaging step plastic under the secant form
  ModelOptions options;
  double confining;
  Tensor2 pre;       // strain reached (in 20 steps) before the tested step
  Tensor2 step;      // the tested increment
  bool expect_plastic;
  bool expect_damage_growth;
};

// Relative error (Frobenius) of the analytic tangent against central differences.
double tangent_error(const Parameters& p, const Case& c, double& nonlocal_error) {
  const State s = preloaded(p, c.options, c.confining, c.pre);
  const Tensor2 e = c.pre + c.step;
  const double eq = c.options.damage ? local_equivalent_strain(p, c.options, s, e) : 0.0;
  const Update u = update(p, c.options, s, e, eq, true);
  EXPECT_EQ(u.status, UpdateStatus::ok);
  EXPECT_EQ(u.state.plastic, c.expect_plastic) << c.label;
  EXPECT_EQ(u.state.damage_growing, c.expect_damage_growth) << c.label;
  const double h = 1e-7;
  Tangent fd;
  const Mandel em = to_mandel(e);
  for (int a = 0; a < 6; ++a) {
    Mandel d = Mandel::Zero();
    d(a) = h;
    const Mandel sp = to_mandel(update(p, c.options, s, from_mandel(em + d), eq, false).state.stress);
    const Mandel sm = to_mandel(update(p, c.options, s, from_mandel(em - d), eq, false).state.stress);
    fd.col(a) = (sp - sm) / (2 * h);
  }
  const double he = 1e-7 * eq;
  const Mandel dnl = (to_mandel(update(p, c.options, s, e, eq + he, false).state.stress) -
                      to_mandel(update(p, c.options, s, e, eq - he, false).state.stress)) / (2 * he);
  nonlocal_error = c.expect_damage_growth ? (u.dstress_dnonlocal - dnl).norm() / dnl.norm()
                                          : u.dstress_dnonlocal.norm();
  return (u.tangent - fd).norm() / fd.norm();
}

}  // namespace

TEST(Tangent, MatchesCentralDifferences) {
  const Tensor2 shear_pre = diag(0.0015, -0.0045, 0.0), crushing_pre = diag(0.003, -0.009, 0.0);
  // Deviatoric (I1 fixed, J2 up) so that ε_eq grows under every strain reference.
  Tensor2 skew_step = diag(2e-5, -2e-5, 0.0);
  skew_step(0, 1) = skew_step(1, 0) = 1e-5;
  ModelOptions total_initial = options_with(DamageDriver::total);
  total_initial.strain_reference = StrainReference::initial;
  const std::vector<Case> cases{
      {"elastic", "bentheim", -1, mcc_only(), -250e6, diag(1e-4, -3e-4, 0), skew_step, false, false},
      {"plastic cap (MCC)", "tuffeau", -1, mcc_only(), -6e6, shear_pre, skew_step, true, false},
      {"plastic dry side (MCC)", "tuffeau", -1, mcc_only(), -1e6, diag(0.003, -0.008, 0), skew_step, true, false},
      {"plastic + damage (total)", "tuffeau", 0.2, options_with(DamageDriver::total), -4e6, crushing_pre, skew_step, true, true},
      {"plastic + damage (plastic)", "tuffeau", 0.2, options_with(DamageDriver::plastic), -4e6, crushing_pre, skew_step, true,
       true},
      {"damaging elastic (total, initial)", "tuffeau", -1, total_initial, -4e6, diag(0.001, -0.003, 0.0), skew_step,
       false, true},
      {"plastic + damage (incremental)", "tuffeau", -1, options_with(DamageDriver::total, StressForm::incremental), -4e6,
       diag(0.002, -0.006, 0.0), skew_step, true, true},
  };
  for (const Case& c : cases) {
    Parameters p = preset_or_die(c.rock);
    if (c.theta >= 0.0) p.theta = c.theta;
    double nonlocal_error = 0.0;
    const double err = tangent_error(p, c, nonlocal_error);
    // Central differences with h = 1e-7 resolve a tangent to ~1e-8 here (return mapping
    // converged to |F| ≤ 1e-14 p_c²); 1e-6 is the bound.
    EXPECT_LT(err, 1e-6) << c.label;
    EXPECT_LT(nonlocal_error, 1e-6) << c.label;
  }
}
