// The FEM's implicit dynamics (docs/model.md §5, "Implicit dynamics"): the first longitudinal
// period of an elastic bar, the energy balance of an elastic-plastic run.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "crushband/fem/gradient_damage.hpp"
#include "fem_support.hpp"

using namespace crushband;

namespace {

struct Sample {
  double time, strain, bottom_force;
  fem::Measures m;
};

// Drives the platen to γ_a = target in steps of [fem] initial_step, keeping every step's measures.
std::vector<Sample> follow(const scene::Scene& s, double target) {
  fem::GradientDamageSolver solver(s);
  fem::LoadPathState state = fem::load_path_start(solver, s);
  std::vector<Sample> out;
  const fem::LoadPathResult r = fem::follow_load_path(solver, s, target, state, [&](const fem::NewtonReport&, double, double) {
    const fem::Measures m = solver.measures();
    out.push_back({m.time, m.axial_strain, m.bottom_force, m});
    return true;
  });
  EXPECT_TRUE(r.completed) << r.diagnostic;
  return out;
}

// Residual of the least-squares fit of f(t) by a line plus the first `harmonics` harmonics of ω.
double fit_residual(const std::vector<double>& t, const std::vector<double>& f, double omega, int harmonics) {
  Eigen::MatrixXd A(t.size(), 2 + 2 * harmonics);
  for (std::size_t k = 0; k < t.size(); ++k) {
    A(k, 0) = 1.0, A(k, 1) = t[k];
    for (int n = 1; n <= harmonics; ++n)
      A(k, 2 * n) = std::sin(n * omega * t[k]), A(k, 2 * n + 1) = std::cos(n * omega * t[k]);
  }
  const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(f.data(), Eigen::Index(f.size()));
  return (A * A.colPivHouseholderQr().solve(b) - b).norm();
}

// The angular frequency of the best fit within ±25 % of `guess` (golden-section search).
double fitted_frequency(const std::vector<double>& t, const std::vector<double>& f, double guess) {
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.75 * guess, hi = 1.25 * guess;
  while (hi - lo > 1e-6 * guess) {
    const double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
    if (fit_residual(t, f, a, 3) < fit_residual(t, f, b, 3)) hi = b;
    else lo = a;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

// A slender strip (W = H/20) between frictionless platens, free sides, the top platen moving at
// constant speed from rest: a fixed-fixed bar, whose bottom force is the quasi-static ramp plus a
// sawtooth of the first longitudinal period T = 2H/c, c = √(E/((1 − ν²)ρ)) in plane strain with
// σ_xx = 0. Fitting a line and the first three harmonics of ω over 3.5 periods gives T = 2π/ω
// (the fit, not zero crossings, since the jumps ring with the mesh's dispersion). Love's
// lateral-inertia correction ½(ν/(1−ν))²(πW/H)²/12 is 1.4e-4; generalized-α's period error is
// second order in ωΔt. Measured: 0.65 % at 40 steps per period, 0.44 % at 80 (so about 0.28 % of
// it is the time step's, the rest the fit's over 3.5 periods): 1 % holds with margin.
TEST(FemDynamics, ElasticBarVibratesAtItsFirstLongitudinalPeriod) {
  const double W = 2e-3, H = 40e-3, speed = 0.1;
  scene::Scene s = fem_testing::fem_scene("bentheim", W, H, 0.5e-3, -10e6);
  fem_testing::elastic(s);
  s.loading.contact = scene::PlatenContact::frictionless;
  s.loading.platen_speed = speed;
  s.fem->dynamics = scene::FemDynamics::implicit;
  const material::Parameters& p = s.model.parameters;
  const double modulus = p.E / (1.0 - p.nu * p.nu), period = 2.0 * H / std::sqrt(modulus / p.rho0);
  s.fem->initial_step = speed * period / 40.0 / H;
  const std::vector<Sample> run = follow(s, 3.5 * period * speed / H);
  std::vector<double> t, deviation;
  for (const Sample& x : run) {
    t.push_back(x.time);
    // Beyond the confinement, against the quasi-static E'·W·γ_a (compression negative).
    deviation.push_back((x.bottom_force - s.loading.confining * W) + modulus * W * x.strain);
  }
  const double measured = 2.0 * M_PI / fitted_frequency(t, deviation, 2.0 * M_PI / period);
  EXPECT_NEAR(measured / period, 1.0, 0.01) << "T = " << measured << " s against " << period << " s";
}

namespace {

// W_ext + W_cp − (E_kin + W_el + D_p + D_d), of the measures of one step.
double energy_defect(const fem::Measures& m) {
  return m.external_work + m.confinement_plastic_work -
         (m.kinetic_energy + m.elastic_energy + m.plastic_dissipation + m.damage_dissipation);
}

}  // namespace

// The notched Bentheim specimen (2 mm, Cam-Clay with damage off) through yield to γ_a = 1 % with
// ρ∞ = 1, which has no numerical dissipation in a linear problem: the balance
// W_ext + W_cp = E_kin + W_el + D_p + D_d holds up to the split of each step's stress power, whose
// remainder is of second order in the step (energy.hpp): 1 % of W_ext at 50 steps.
TEST(FemDynamics, EnergyBalanceHoldsThroughYield) {
  scene::Scene s = fem_testing::fem_scene("bentheim", 18.4e-3, 38.1e-3, 2e-3, -250e6);
  s.geometry.notch = scene::Notch{2e-3, 2e-3};
  s.model.options.damage = false;
  s.model.damage.model = scene::NonlocalModel::none;
  s.loading.platen_speed = 10.0;  // fast enough for the kinetic energy to count
  s.fem->dynamics = scene::FemDynamics::implicit;
  s.fem->spectral_radius = 1.0;
  s.fem->initial_step = 2.5e-4;  // Δt = 0.95 µs, 0.08 of the transit time H/c
  const std::vector<Sample> run = follow(s, 0.01);
  const fem::Measures& end = run.back().m;
  EXPECT_GT(end.plastic_dissipation, 0.1 * end.external_work);
  EXPECT_GT(end.kinetic_energy, 0.02 * end.external_work);
  EXPECT_NEAR(energy_defect(end) / end.external_work, 0.0, 0.01)
      << "W_ext " << end.external_work << ", E_kin " << end.kinetic_energy << ", W_el " << end.elastic_energy
      << ", D_p " << end.plastic_dissipation << ", W_cp " << end.confinement_plastic_work;
}

// The shipped Tuffeau −4 MPa scene (cap side), where the quasi-static Newton has no solution at
// the onset of crushing (docs/model.md §5), in implicit dynamics on a 7 mm mesh: it passes the snap
// (the whole specimen crushes, d → 1, E_kin/W_ext above 0.1) and reaches γ_a = 1 % within 180 time
// steps. The budget is the predictor's and the step control's: with u_n+1 = u_n + Δt v_n + ½Δt² a_n
// the run takes 157 steps to 1 % (211 while only steps of ≤ 4 Newton iterations counted as easy);
// with the quasi-static predictor (platen increment spread linearly over the height, the motion
// forgotten) it took 669 (with ≤ 4), the time step stuck near 3e-6 of γ_a after the snap.
TEST(FemDynamics, TuffeauOnTheCapPassesTheCrushingSnapToOnePercent) {
  const std::vector<std::string> overrides{"fem.dynamics=\"implicit\"", "fem.element_size=7e-3"};
  const scene::Scene s = scene::load_scene(CRUSHBAND_SOURCE_DIR "/cases/tuffeau_4p0.toml", overrides);
  fem::GradientDamageSolver solver(s);
  fem::LoadPathState state = fem::load_path_start(solver, s);
  double max_damage = 0.0, max_kinetic_ratio = 0.0;
  const fem::LoadPathResult r =
      fem::follow_load_path(solver, s, 0.01, state, [&](const fem::NewtonReport&, double, double) {
        const fem::Measures m = solver.measures();
        max_damage = std::max(max_damage, m.max_damage);
        if (m.external_work > 0.0) max_kinetic_ratio = std::max(max_kinetic_ratio, m.kinetic_energy / m.external_work);
        return state.steps < 180;
      });
  EXPECT_TRUE(r.completed) << r.diagnostic << " at gamma_a = " << state.strain << " after " << state.steps
                           << " steps";
  EXPECT_GT(max_damage, 0.99);
  EXPECT_GT(max_kinetic_ratio, 0.1);
}
