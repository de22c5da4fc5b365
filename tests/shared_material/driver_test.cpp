// What each damage driver feeds into ε_eq (docs/model.md §1, "Open readings"), against hand values
// of de Vree's Eq. 2 for Tuffeau (k = 10, ν = 0.14):
//   A = (k − 1)/(2k(1 − 2ν)) = 9/14.4 = 0.625,  B = (k − 1)/(1 − 2ν) = 12.5,  C = 2k/(1 + ν)² = 20/1.2996,
//   ε_eq = A·I1 + √(B²I1² + C·J2)/(2k),  J2 = 3 tr(ε·ε) − I1².
// Uniaxial ε_xx = e: I1 = e, J2 = 2e², so ε_eq = e·(A + √(B² + 2C)/20) for e > 0 and
// |e|·(−A + √(B² + 2C)/20) for e < 0, with √(B² + 2C) = √187.02870 = 13.675844:
//   extension   ε_eq = 1.3087921854240732·e,   compression ε_eq = 0.05879218542407294·|e|.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "crushband/material/cam_clay.hpp"
#include "crushband/material/damage.hpp"
#include "test_support.hpp"

using namespace crushband::material;
using namespace crushband::material::testing;

namespace {
constexpr double extension_factor = 1.3087921854240732, compression_factor = 0.05879218542407294;
// Hand values are closed forms evaluated in double precision; Eq. 2 costs a few roundings.
constexpr double hand_tolerance = 1e-14;

ModelOptions driven_by(DamageDriver driver, StrainReference reference = StrainReference::stress_free) {
  ModelOptions o;
  o.driver = driver;
  o.strain_reference = reference;
  return o;
}

// The pre-stressed Tuffeau state at σ_c = −2.5 MPa with a plastic strain that differs from the
// total strain, so that each driver's choice of tensor shows in ε_eq.
State state_with_plastic_strain(const Parameters& p) {
  State s = initial_state(p, -2.5e6);
  s.strain = diag(-4e-3, 1e-3, 0.0);
  s.plastic_strain = diag(1e-3, 0.0, 0.0);
  return s;
}
}  // namespace

TEST(DamageDriver, PlasticReadsThePlasticStrainOfTheStartOfTheStep) {
  const Parameters p = preset_or_die("tuffeau");
  const State s = state_with_plastic_strain(p);
  // εᵖ_n = diag(1e-3, 0, 0) is uniaxial extension: ε_eq = 1.3087921854240732e-3, whatever the new
  // total strain and the reference (the reference applies to total strains only).
  for (StrainReference reference : {StrainReference::initial, StrainReference::stress_free}) {
    const ModelOptions o = driven_by(DamageDriver::plastic, reference);
    for (const Tensor2& e : {s.strain, diag(5.4e-3, 0.0, 0.0), diag(-2e-2, 1e-2, 0.0)})
      EXPECT_NEAR(local_equivalent_strain(p, o, s, e), extension_factor * 1e-3, hand_tolerance * 1e-3)
          << to_string(reference);
  }
}

TEST(DamageDriver, TotalAndGatedReadTheStrainFromTheChosenReference) {
  const Parameters p = preset_or_die("tuffeau");
  const State s = state_with_plastic_strain(p);
  // ε = diag(e, 0, 0) with e = −σ_c/K = 2.5e6·2.16/1e9 = 5.4e-3 (K = E/(3(1 − 2ν)) = 1e9/2.16).
  //  initial:     uniaxial extension, ε_eq = 1.3087921854240732·5.4e-3 = 7.067477801289995e-3.
  //  stress_free: ε + εᵉ0 with εᵉ0 = σ_c/(3K)·1 = −(e/3)·1, so I1 = 0 and J2 = 2e² (εᵉ0 has no
  //               deviator): ε_eq = √(2C)·e/(2k) = e/((1 + ν)√k) = 5.4e-3/(1.14·√10) = 1.4979210e-3.
  const double e = 5.4e-3;
  const double from_initial = 7.067477801289995e-3, from_stress_free = 1.497920996921864e-3;
  for (DamageDriver driver : {DamageDriver::total, DamageDriver::gated}) {
    const double initial = local_equivalent_strain(p, driven_by(driver, StrainReference::initial), s, diag(e, 0, 0));
    const double stress_free =
        local_equivalent_strain(p, driven_by(driver, StrainReference::stress_free), s, diag(e, 0, 0));
    EXPECT_NEAR(initial, from_initial, hand_tolerance * from_initial) << to_string(driver);
    EXPECT_NEAR(stress_free, from_stress_free, hand_tolerance * from_stress_free) << to_string(driver);
  }
}

TEST(DamageDriver, PlasticKeepsKappaAtThresholdUntilAfterTheFirstPlasticStep) {
  // Tuffeau, σ_c = −2.5 MPa, plane-strain compression ε_xx = −0.3 ε_yy in steps of 1e-4.
  const Parameters p = preset_or_die("tuffeau");
  const ModelOptions o = driven_by(DamageDriver::plastic);
  State s = initial_state(p, -2.5e6);
  int first_plastic = 0, elastic_steps_past_threshold = 0;
  for (int i = 1; i <= 120; ++i) {
    const Tensor2 e = diag(0.3, -1.0, 0.0) * (1e-4 * i);
    const double eq = local_equivalent_strain(p, o, s, e);
    // The lag: ε_eq of step n+1 is that of εᵖ_n, the state the step starts from.
    EXPECT_EQ(eq, equivalent_strain(p, s.plastic_strain)) << "step " << i;
    const Update u = update(p, o, s, e, eq, false);
    ASSERT_EQ(u.status, UpdateStatus::ok);
    if (first_plastic == 0) {
      // Up to and including the first plastic step εᵖ_n = 0: κ stays at κ0, d at 0, although the
      // total strain's ε_eq may already exceed κ0.
      EXPECT_EQ(u.state.kappa, p.kappa0) << "step " << i;
      EXPECT_EQ(u.state.damage, 0.0) << "step " << i;
      if (!u.state.plastic && equivalent_strain(p, e + s.initial_elastic_strain) > p.kappa0)
        ++elastic_steps_past_threshold;
      if (u.state.plastic) first_plastic = i;
    } else {
      EXPECT_EQ(u.state.kappa, std::max(s.kappa, equivalent_strain(p, s.plastic_strain))) << "step " << i;
    }
    s = u.state;
  }
  std::printf("first plastic step %d, %d elastic steps with total-strain eps_eq > kappa0, final d = %.3f\n",
              first_plastic, elastic_steps_past_threshold, s.damage);
  ASSERT_GT(first_plastic, 1);
  EXPECT_GT(elastic_steps_past_threshold, 0);  // the total driver would have damaged these
  EXPECT_GT(s.damage, 0.1);
}

TEST(DamageDriver, GatedGrowsOnlyInPlasticStepsAndThenToTheHandValue) {
  // From the pre-stressed state (reference initial) at σ_c = −2.5 MPa, one step each:
  //  ε_xx = +5e-4: elastic (p ≈ −2.27 MPa, q ≈ 0.44 MPa, F < 0), ε_eq = 1.30879·5e-4 > κ0 = 2e-4;
  //  ε_xx = −1e-2: trial at d_n plastic (p_tr ≈ −7.1 MPa beyond p_c0 = −6.7 MPa), ε_eq = 0.0587922·1e-2.
  const Parameters p = preset_or_die("tuffeau");
  const State s0 = initial_state(p, -2.5e6);
  struct Step {
    double e, eq;
    bool plastic;  // the trial at d_n lies outside the yield surface
  };
  for (const Step& step : {Step{5e-4, extension_factor * 5e-4, false}, Step{-1e-2, compression_factor * 1e-2, true}}) {
    for (DamageDriver driver : {DamageDriver::total, DamageDriver::gated}) {
      const ModelOptions o = driven_by(driver, StrainReference::initial);
      const Update u = local_step(p, o, s0, diag(step.e, 0, 0));
      ASSERT_EQ(u.status, UpdateStatus::ok);
      // The gate looks at the trial at d_n (here d = 0): the MCC update says whether it is outside.
      ASSERT_EQ(update(p, mcc_only(), s0, diag(step.e, 0, 0), 0.0, false).state.plastic, step.plastic) << step.e;
      const bool grows = driver == DamageDriver::total || step.plastic;
      EXPECT_EQ(u.state.damage_growing, grows) << to_string(driver) << " " << step.e;
      const double expected = grows ? step.eq : p.kappa0;
      EXPECT_NEAR(u.state.kappa, expected, hand_tolerance * expected) << to_string(driver) << " " << step.e;
    }
  }
}

namespace {
// The local Tuffeau point of PlasticKeepsKappaAtThresholdUntilAfterTheFirstPlasticStep: from the
// pre-stressed state at σ_c = −2.5 MPa along ε = e·diag(0.3, −1, 0), steps of Δe, ε̄ the local ε_eq
// of the plastic driver, lagged (εᵖ_n) or implicit (the predicted εᵖ_n+1).
const Tensor2 path_direction = diag(0.3, -1.0, 0.0);

Update plastic_driver_step(const Parameters& p, const State& s, const Tensor2& e, bool implicit) {
  const ModelOptions o = driven_by(DamageDriver::plastic);
  const double eq = implicit ? predicted_equivalent_strain(p, o, s, e) : local_equivalent_strain(p, o, s, e);
  return update(p, o, s, e, eq, false);
}

// d and σ_yy at e = 4e-4·k, k = 1…30 (to e = 1.2e-2), common to every step count divisible by 30.
struct PathSamples {
  std::vector<double> damage, stress;
};
PathSamples drive_plastic(const Parameters& p, bool implicit, int steps) {
  State s = initial_state(p, -2.5e6);
  PathSamples out;
  for (int i = 1; i <= steps; ++i) {
    const Update u = plastic_driver_step(p, s, path_direction * (1.2e-2 * i / steps), implicit);
    EXPECT_EQ(u.status, UpdateStatus::ok);
    s = u.state;
    if ((i * 30) % steps == 0) out.damage.push_back(s.damage), out.stress.push_back(s.stress(1, 1));
  }
  return out;
}

double max_gap(const std::vector<double>& a, const std::vector<double>& b) {
  double gap = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) gap = std::max(gap, std::abs(a[k] - b[k]));
  return gap;
}
}  // namespace

TEST(DamageDriver, PredictedPlasticStrainIsTheUpdatesAtFrozenDamage) {
  const Parameters p = preset_or_die("tuffeau");
  const ModelOptions o = driven_by(DamageDriver::plastic);
  State s = initial_state(p, -2.5e6);
  int plastic = 0, damaging = 0;
  for (int i = 1; i <= 700; ++i) {
    const Tensor2 e = path_direction * (1e-5 * i);
    const Tensor2 predicted = predicted_plastic_strain(p, o, s, e);
    // At any ε̄ ≤ κ_n damage keeps d_n, and the update's εᵖ_n+1 is the prediction bit for bit
    // (elastic steps: εᵖ_n). With κ growing, the moduli f(d_n+1) < f(d_n) change the return.
    for (double nonlocal : {s.kappa, 0.5 * s.kappa})
      EXPECT_EQ(predicted, update(p, o, s, e, nonlocal, false).state.plastic_strain) << "e = " << 1e-5 * i;
    const Update u = plastic_driver_step(p, s, e, true);
    plastic += u.state.plastic;
    damaging += u.state.damage_growing;
    s = u.state;
  }
  std::printf("%d plastic, %d damaging steps of 700\n", plastic, damaging);
  EXPECT_GT(plastic, 100);  // the path yields before e = 7e-3
  EXPECT_GT(damaging, 10);  // and starts to crush
}

// The lag is one step's Δεᵖ, so the gap between the drivers is first order in the step: past the
// snap of the first damage growth (d′(κ0) = 1/κ0 + ab = 5390, which the coarser steps do not
// resolve), each halving of Δe halves the largest gaps in d and σ_yy along the path.
TEST(DamageDriver, ImplicitAndLaggedPlasticDriversAgreeAsTheStepGoesToZero) {
  const Parameters p = preset_or_die("tuffeau");
  double previous_d = 0.0, previous_stress = 0.0;
  for (int steps : {1920, 3840, 7680, 15360}) {
    const PathSamples lagged = drive_plastic(p, false, steps), implicit = drive_plastic(p, true, steps);
    const double gap_d = max_gap(lagged.damage, implicit.damage), gap_stress = max_gap(lagged.stress, implicit.stress);
    std::printf("%5d steps: largest gap in d %.3e, in syy %.3e Pa\n", steps, gap_d, gap_stress);
    if (steps > 1920) {  // first order: the ratio tends to 2 (measured 2.07 → 2.01 over these)
      EXPECT_NEAR(previous_d / gap_d, 2.0, 0.25) << steps;
      EXPECT_NEAR(previous_stress / gap_stress, 2.0, 0.25) << steps;
    }
    previous_d = gap_d, previous_stress = gap_stress;
  }
}
