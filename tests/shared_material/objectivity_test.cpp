// Objectivity of the material update (docs/model.md §1–2): every material function is isotropic,
// so a rigidly rotated state under the rotated strain increment gives the rotated stress and the
// same scalar history, whatever damage and plasticity did before.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "crushband/material/damage.hpp"
#include "test_support.hpp"

using namespace crushband::material;
using namespace crushband::material::testing;

namespace {

Tensor2 rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

State rotated(const State& s, const Tensor2& q) {
  auto rot = [&](const Tensor2& t) { return Tensor2(q * t * q.transpose()); };
  State r = s;
  r.strain = rot(s.strain);
  r.elastic_strain = rot(s.elastic_strain);
  r.plastic_strain = rot(s.plastic_strain);
  r.stress = rot(s.stress);
  r.initial_elastic_strain = rot(s.initial_elastic_strain);
  return r;
}

// A plane-strain compression with in-plane shear, so the state has no special axes: plastic,
// and (with damage on) damaged, at its end.
State loaded_state(const Parameters& p, const ModelOptions& o, const Tensor2& rate, int steps) {
  State s = initial_state(p, -4e6);
  for (int i = 1; i <= steps; ++i) {
    const Update u = local_step(p, o, s, rate * double(i));
    EXPECT_EQ(u.status, UpdateStatus::ok) << "step " << i;
    s = u.state;
  }
  return s;
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(a), std::abs(b)); }

struct Reading {
  const char* label;
  ModelOptions options;
};

ModelOptions reading(DamageDriver driver, StrainReference reference, StressForm form) {
  ModelOptions o;
  o.driver = driver;
  o.strain_reference = reference;
  o.stress_form = form;
  return o;
}

}  // namespace

TEST(Objectivity, RotatedStateUnderRotatedIncrementGivesRotatedStress) {
  Parameters p = preset_or_die("tuffeau");
  p.theta = 0.2;  // as in tangent_test: a low θ keeps damaging steps plastic under the secant form
  Tensor2 rate = diag(0.3, -1.0, 0.0), step = diag(0.2, -1.0, 0.05);
  rate(0, 1) = rate(1, 0) = 0.2;
  step(0, 1) = step(1, 0) = -0.4;
  rate *= 5e-5;
  step *= 1e-4;
  const std::vector<Reading> readings{
      {"plastic", reading(DamageDriver::plastic, StrainReference::stress_free, StressForm::secant)},
      {"total, initial", reading(DamageDriver::total, StrainReference::initial, StressForm::secant)},
      {"gated, stress_free", reading(DamageDriver::gated, StrainReference::stress_free, StressForm::secant)},
      {"total, incremental", reading(DamageDriver::total, StrainReference::stress_free, StressForm::incremental)},
  };
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const std::vector<Tensor2> rotations{rotation(z, 0.3), rotation(z, 1.0), rotation(z, -2.5),
                                       rotation(z, 0.5 * std::numbers::pi), rotation({1.0, 2.0, 3.0}, 0.8)};
  double worst = 0.0;
  for (const Reading& r : readings) {
    const State s = loaded_state(p, r.options, rate, 150);
    ASSERT_TRUE(s.plastic) << r.label;
    ASSERT_GT(s.damage, 0.1) << r.label;
    const Tensor2 e = s.strain + step;
    const Update u = local_step(p, r.options, s, e);
    ASSERT_EQ(u.status, UpdateStatus::ok) << r.label;
    ASSERT_TRUE(u.state.plastic && u.state.damage_growing) << r.label;
    for (const Tensor2& q : rotations) {
      const State sr = rotated(s, q);
      const Update ur = local_step(p, r.options, sr, q * e * q.transpose());
      ASSERT_EQ(ur.status, UpdateStatus::ok) << r.label;
      auto rotation_error = [&](const Tensor2& got, const Tensor2& original) {
        return (got - q * original * q.transpose()).norm() / original.norm();
      };
      const double err = std::max({rotation_error(ur.state.stress, u.state.stress),
                                   rotation_error(ur.state.elastic_strain, u.state.elastic_strain),
                                   rotation_error(ur.state.plastic_strain, u.state.plastic_strain),
                                   relative(mean(ur.state.stress), mean(u.state.stress)),
                                   relative(von_mises(ur.state.stress), von_mises(u.state.stress)),
                                   relative(ur.state.damage, u.state.damage), relative(ur.state.pc, u.state.pc),
                                   relative(ur.state.kappa, u.state.kappa)});
      worst = std::max(worst, err);
      EXPECT_EQ(ur.state.plastic, u.state.plastic) << r.label;
      // The inputs carry the rotation's rounding (~1e-16); the update is smooth in them (the return
      // mapping converged to |F| ≤ 1e-14 p_c², d'(κ)·κ = O(10) amplifying κ's rounding): measured
      // ~3e-15, so 1e-12 leaves a wide margin while an anisotropic term shows at O(1e-3) or more.
      EXPECT_LT(err, 1e-12) << r.label;
    }
  }
  std::printf("objectivity: worst relative difference %.2e\n", worst);
}
