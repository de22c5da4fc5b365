// The energy bookkeeping of an update (energy.hpp), which the SPH's and the FEM's energy balances
// are built from.
#include <gtest/gtest.h>

#include <cmath>

#include "crushband/material/energy.hpp"
#include "test_support.hpp"

namespace crushband::material {
namespace {

using testing::diag;

// (σ − σ_c1) : Δε with the trapezoidal stress: the work the solvers add up.
double trapezoidal_power(const State& n, const State& next, double confining) {
  return (0.5 * (n.stress + next.stress) - confining * Tensor2::Identity()).cwiseProduct(next.strain - n.strain).sum();
}

struct PathEnergy {
  double power = 0.0, stored = 0.0, plastic = 0.0, damage = 0.0, confinement = 0.0;
  double balance_error() const { return power - (stored + plastic + damage - confinement); }
};

// Uniaxial plane-strain compression to `strain` at σ_c in `steps` equal local steps.
PathEnergy compress(const Parameters& p, const ModelOptions& o, double confining, double strain, int steps) {
  State s = initial_state(p, confining);
  PathEnergy e;
  const double stored_start = stored_energy(p, o.degradation, s, confining);
  for (int i = 1; i <= steps; ++i) {
    const Update u = testing::local_step(p, o, s, diag(0.0, -strain * i / steps, 0.0));
    EXPECT_EQ(u.status, UpdateStatus::ok);
    const StepEnergy step = step_energy(p, o.degradation, s, u.state, confining);
    EXPECT_GE(step.plastic, 0.0);  // σ_n+1:Δεᵖ = Δφ p p_c on the yield surface
    EXPECT_GE(step.damage, 0.0);   // f never rises
    e.power += trapezoidal_power(s, u.state, confining);
    e.plastic += step.plastic, e.damage += step.damage, e.confinement += step.confinement;
    s = u.state;
  }
  e.stored = stored_energy(p, o.degradation, s, confining) - stored_start;
  return e;
}

// Linear elasticity: the trapezoidal power is the exact change of Ψ − σ_c tr εᵉ. That change is
// a difference of terms ~σ_c²/K, some 10³ times the work here: so 1e-9 of it is rounding.
TEST(Energy, ElasticStepsStoreExactlyTheirWork) {
  const Parameters p = testing::preset_or_die("bentheim");
  const PathEnergy e = compress(p, ModelOptions{}, -250e6, 1e-4, 7);
  EXPECT_EQ(e.plastic, 0.0);
  EXPECT_EQ(e.damage, 0.0);
  EXPECT_NEAR(e.balance_error(), 0.0, 1e-9 * e.power);
  EXPECT_GT(e.power, 0.0);
}

// Plastic flow and damage (Bentheim past its peak): the split leaves a remainder of second order
// per step, so of first order over the path: halving the step halves it (ratio 2 ± 0.3).
TEST(Energy, PlasticAndDamageSplitThePowerToFirstOrderInTheStep) {
  const Parameters p = testing::preset_or_die("bentheim");
  const ModelOptions o = testing::options_with(DamageDriver::plastic);
  const PathEnergy coarse = compress(p, o, -250e6, 0.02, 200), fine = compress(p, o, -250e6, 0.02, 400);
  EXPECT_GT(fine.plastic, 0.1 * fine.power);
  EXPECT_GT(fine.damage, 0.01 * fine.power);
  EXPECT_LT(std::abs(fine.balance_error()), 0.01 * fine.power);
  EXPECT_NEAR(coarse.balance_error() / fine.balance_error(), 2.0, 0.3)
      << coarse.balance_error() << " " << fine.balance_error() << " of " << fine.power;
}

}  // namespace
}  // namespace crushband::material
