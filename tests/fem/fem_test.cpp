// The FEM reference (docs/model.md §5): patch test on a distorted mesh, quadratic Newton in a plastic
// step, the reaction identity, l → 0 consistency of the gradient equation, and the Peerlings
// et al. (1996) bar against its analytic solution.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <functional>
#include <map>
#include <sched.h>

#include "crushband/fem/checkpoint.hpp"
#include "crushband/fem/gradient_damage.hpp"
#include "crushband/material/presets.hpp"
#include "crushband/scene/input.hpp"
#include "fem_support.hpp"

using namespace crushband;
using fem::Customisation;
using fem::GradientDamageSolver;
using fem_testing::elastic;
using fem_testing::fem_scene;

namespace {

// The notched Bentheim specimen at 1 mm with Cam-Clay alone (no damage).
scene::Scene notched_cam_clay() {
  scene::Scene s = fem_scene("bentheim", 18.4e-3, 38.1e-3, 1e-3, -250e6);
  s.geometry.notch = scene::Notch{2e-3, 2e-3};
  s.model.options.damage = false;
  s.model.damage.model = scene::NonlocalModel::none;
  return s;
}

// Load in equal steps to u_y(top) = target; every step must converge.
void load(GradientDamageSolver& solver, double target, int steps) {
  for (int k = 1; k <= steps; ++k) {
    const fem::NewtonReport r = solver.solve(target * k / steps, 1.0);
    ASSERT_TRUE(r.converged) << "step " << k << ": " << r.failure;
    solver.commit();
  }
}

}  // namespace

// Homogeneous plane-strain compression with frictionless platens under confinement σ_c:
// Δσ_yy = E/(1 − ν²)·Δε_yy, σ_xx = σ_c, on a randomly distorted mesh, to 1e-10.
TEST(Fem, PatchTestOnADistortedMesh) {
  scene::Scene s = fem_scene("bentheim", 10e-3, 20e-3, 2e-3, -50e6);
  elastic(s);
  s.loading.contact = scene::PlatenContact::frictionless;
  GradientDamageSolver solver(s, {.stiffness_scale = {}, .mesh_distortion = 0.3});
  const double strain = -1e-3;
  load(solver, strain * 20e-3, 1);
  const fem::Measures m = solver.measures();
  const auto& p = s.model.parameters;
  const double syy = -50e6 + p.E / (1 - p.nu * p.nu) * strain;
  const double expected_force = syy * 10e-3;
  const double szz = -50e6 + p.nu * (syy + 50e6);
  const double sm = (-50e6 + syy + szz) / 3.0;
  const double q = std::sqrt(1.5 * ((-50e6 - sm) * (-50e6 - sm) + (syy - sm) * (syy - sm) + (szz - sm) * (szz - sm)));
  EXPECT_NEAR(m.axial_force / expected_force, 1.0, 1e-10);
  EXPECT_NEAR(m.bottom_force / expected_force, 1.0, 1e-10);
  EXPECT_NEAR(m.face_force / expected_force, 1.0, 1e-10);
  EXPECT_NEAR(m.von_mises / q, 1.0, 1e-10);
  // The L2 projection to nodes reproduces the uniform stress at every node.
  for (double v : solver.nodal_field("stress_yy")) EXPECT_NEAR(v / syy, 1.0, 1e-10);
  for (double v : solver.nodal_field("stress_xx")) EXPECT_NEAR(v / -50e6, 1.0, 1e-10);
}

// A hardening plastic step of the notched Bentheim specimen (Cam-Clay, no damage): the residual
// falls quadratically, r_k+1 ≈ C r_k², until round-off.
TEST(Fem, NewtonConvergesQuadraticallyInAPlasticStep) {
  GradientDamageSolver solver(notched_cam_clay());
  const double H = 38.1e-3;
  load(solver, -0.008 * H, 8);
  const fem::NewtonReport r = solver.solve(-0.0085 * H, 1.0);
  ASSERT_TRUE(r.converged) << r.failure;
  std::printf("residual history:");
  for (double v : r.residuals) std::printf(" %.3e", v);
  std::printf("\n");
  ASSERT_GE(r.residuals.size(), 3u);
  // Rates over the iterations well above round-off (1e-11 of the first residual).
  int checked = 0;
  for (std::size_t k = 1; k + 1 < r.residuals.size(); ++k)
    if (r.residuals[k + 1] > 1e-11 && r.residuals[k] < 0.1) {
      EXPECT_GT(std::log(r.residuals[k + 1]) / std::log(r.residuals[k]), 1.7) << "iteration " << k;
      ++checked;
    }
  EXPECT_GE(checked, 1);
  EXPECT_GT(solver.measures().differential_stress, 0.0);
}

// fem.plastic_driver = "lagged" (docs/model.md §5): ε̄ of a step solves ε̄ − l²∇²ε̄ = ε_eq(εᵖ_n), a
// source the step cannot change, so two steps from one committed state to different platen
// displacements give one ε̄ field, to the Newton tolerance. The implicit driver's source is
// εᵖ_n+1 of the iterate: there the two differ (by 26 % of ε̄ beside the notch tip, measured).
TEST(Fem, TheLaggedPlasticDriverFeedsTheGradientEquationTheCommittedPlasticStrain) {
  const double H = 38.1e-3;
  // ε̄ beside the notch tip after 8 steps to u_y = −0.008 H and one more to `target`.
  auto nonlocal_after = [&](scene::PlasticDriver driver, double target) {
    scene::Scene s = fem_scene("bentheim", 18.4e-3, H, 2e-3, -250e6);
    s.geometry.notch = scene::Notch{2e-3, 2e-3};
    s.model.damage.model = scene::NonlocalModel::gradient;
    s.fem->plastic_driver = driver;
    GradientDamageSolver solver(s);
    load(solver, -0.008 * H, 8);
    const fem::NewtonReport r = solver.solve(target, 1.0);
    EXPECT_TRUE(r.converged) << r.failure;
    solver.commit();
    return solver.nonlocal_strain_at(6e-3, 0.5 * H);
  };
  const double lagged = nonlocal_after(scene::PlasticDriver::lagged, -0.0082 * H);
  EXPECT_GT(lagged, 1e-5);
  EXPECT_NEAR(nonlocal_after(scene::PlasticDriver::lagged, -0.0086 * H), lagged, 1e-8 * lagged);
  const double implicit = nonlocal_after(scene::PlasticDriver::implicit, -0.0082 * H);
  EXPECT_GT(std::abs(nonlocal_after(scene::PlasticDriver::implicit, -0.0086 * H) - implicit), 1e-2 * implicit);
}

// The phase timer counts what the Newton loop does, exactly: per load step one assembly per
// iteration and one more for the first residual, one factorisation and back-substitution per
// iteration (convergence is tested before them), 9 point updates (QGauss(3)) per cell and assembly.
TEST(Fem, PhaseTimerCountsOneFactorisationPerNewtonIteration) {
  GradientDamageSolver solver(notched_cam_clay());
  const long steps = 6;
  long iterations = 0;
  for (long k = 1; k <= steps; ++k) {
    const fem::NewtonReport r = solver.solve(-0.001 * 38.1e-3 * double(k), 1.0);
    ASSERT_TRUE(r.converged) << "step " << k << ": " << r.failure;
    iterations += r.iterations;
    solver.commit();
  }
  std::map<std::string, fem::PhaseTime> phase;
  for (const fem::PhaseTime& p : solver.phase_times()) phase[p.name] = p;
  std::printf("%ld steps, %ld iterations\n%s", steps, iterations, solver.phase_table().c_str());
  EXPECT_EQ(phase["setup"].calls, 1u);
  const auto assemblies = static_cast<unsigned long>(iterations + steps);
  EXPECT_EQ(phase["assembly"].calls, assemblies);
  EXPECT_EQ(phase["factorisation"].calls, static_cast<unsigned long>(iterations));
  EXPECT_EQ(phase["solve"].calls, static_cast<unsigned long>(iterations));
  EXPECT_EQ(phase["material update (in assembly)"].calls, assemblies * solver.cells() * 9);
  EXPECT_GT(phase["factorisation"].seconds, 0.0);
}

// The reaction equals (1/H)∫(σ_yy − σ_c)dΩ + σ_c W to Newton tolerance in a plastic, non-uniform
// state; the face integral of σ_yy (cell averages) agrees to the discretisation error.
TEST(Fem, ReactionEqualsTheIntegralOfAxialStress) {
  GradientDamageSolver solver(notched_cam_clay());
  load(solver, -0.009 * 38.1e-3, 9);
  const fem::Measures m = solver.measures();
  std::printf("reaction %.9e, volume form %.9e, face integral %.9e N/m\n", m.axial_force, m.volume_force, m.face_force);
  EXPECT_NEAR(m.volume_force / m.axial_force, 1.0, 1e-8);
  EXPECT_NEAR(m.bottom_force / m.axial_force, 1.0, 1e-8);
  EXPECT_NEAR(m.face_force / m.axial_force, 1.0, 0.02);
}

// The gradient equation ε̄ − l²∇²ε̄ = ε_eq: as l → 0, ε̄ tends to the projection of ε_eq, the
// difference falling as l² (damage held off by a large κ0, so the fields decouple).
TEST(Fem, NonlocalStrainTendsToTheLocalOneAsLengthVanishes) {
  auto field = [](double l) {
    scene::Scene s = fem_scene("bentheim", 18.4e-3, 38.1e-3, 1e-3, -250e6);
    s.geometry.notch = scene::Notch{2e-3, 2e-3};
    s.model.options.plasticity = false;
    s.model.options.driver = material::DamageDriver::total;
    s.model.parameters.kappa0 = 1.0;  // no damage: ε̄ only smooths ε_eq
    s.model.damage.model = scene::NonlocalModel::gradient;
    s.model.damage.length = l;
    GradientDamageSolver solver(s);
    load(solver, -0.002 * 38.1e-3, 1);
    std::vector<double> v;
    for (double x : {-7.0e-3, -3e-3, 0.0, 5e-3})
      for (double y : {17e-3, 19.05e-3, 25e-3}) v.push_back(solver.nonlocal_strain_at(x, y));
    return Eigen::Map<Eigen::VectorXd>(v.data(), Eigen::Index(v.size())).eval();
  };
  const Eigen::VectorXd limit = field(1e-9);
  const double d1 = (field(2e-4) - limit).norm(), d2 = (field(1e-4) - limit).norm(), d3 = (field(5e-5) - limit).norm();
  std::printf("|ebar_l - ebar_0| at l = 0.2, 0.1, 0.05 mm: %.3e %.3e %.3e (|ebar_0| %.3e)\n", d1, d2, d3, limit.norm());
  EXPECT_NEAR(std::log2(d2 / d3), 2.0, 0.3);
  EXPECT_LT(d3, 0.05 * limit.norm());
}

namespace {

// The Peerlings et al. (1996) bar, x from the centre: weak zone |x| < 5 with E(1 − α), perfect
// damage d = 1 − κ0/κ, ε_eq = ε, implicit gradient ē − l²ē'' = ε, uniform stress s.
// Damaged: l²ē'' = (1 − β)ē with β = s/(E(x)κ0); undamaged: ē − l²ē'' = βκ0.
// Unknowns: two constants per region, s and the damage front ξ; equations: ē'(0) = 0, ē'(L/2) = 0,
// continuity of ē, ē' at the interfaces, ē(ξ) = κ0 and ∫ε = ΔL/2. Returns ē(0).
struct PeerlingsBar {
  double L = 100, W = 10, alpha = 0.1, E = 20000, kappa0 = 1e-4, l = 1;

  struct Region {
    double a, b, beta;
    bool damaged;
  };
  // Basis of region r on [a, b]: two homogeneous solutions and their derivatives. Exponentials
  // decaying from either end (never cosh of large arguments) keep the system well conditioned.
  static void basis(const Region& r, double l, double x, double& f1, double& f2, double& g1, double& g2) {
    if (r.damaged && r.beta > 1) {
      const double w = std::sqrt(r.beta - 1) / l;
      f1 = std::cos(w * (x - r.a)), f2 = std::sin(w * (x - r.a)), g1 = -w * f2, g2 = w * f1;
      return;
    }
    const double k = (r.damaged ? std::sqrt(1 - r.beta) : 1.0) / l;
    f1 = std::exp(-k * (x - r.a)), f2 = std::exp(-k * (r.b - x)), g1 = -k * f1, g2 = k * f2;
  }
  std::vector<Region> regions(double s, double xi) const {
    const double bw = s / ((1 - alpha) * E * kappa0), bo = s / (E * kappa0), h = 0.5 * W, e = 0.5 * L;
    if (xi <= h) return {{0, xi, bw, true}, {xi, h, bw, false}, {h, e, bo, false}};
    return {{0, h, bw, true}, {h, xi, bo, true}, {xi, e, bo, false}};
  }
  // Constants of every region, and the profile and its integral of ε.
  Eigen::VectorXd constants(const std::vector<Region>& R) const {
    const int n = int(R.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * n);
    double f1, f2, g1, g2;
    basis(R[0], l, 0.0, f1, f2, g1, g2);
    A(0, 0) = g1, A(0, 1) = g2;  // ē'(0) = 0
    for (int k = 0; k + 1 < n; ++k) {
      const double x = R[k].b;
      basis(R[k], l, x, f1, f2, g1, g2);
      A(1 + 2 * k, 2 * k) = f1, A(1 + 2 * k, 2 * k + 1) = f2, A(2 + 2 * k, 2 * k) = g1, A(2 + 2 * k, 2 * k + 1) = g2;
      basis(R[k + 1], l, x, f1, f2, g1, g2);
      A(1 + 2 * k, 2 * k + 2) = -f1, A(1 + 2 * k, 2 * k + 3) = -f2, A(2 + 2 * k, 2 * k + 2) = -g1,
                    A(2 + 2 * k, 2 * k + 3) = -g2;
      rhs(1 + 2 * k) = particular(R[k + 1]) - particular(R[k]);
    }
    basis(R[n - 1], l, R[n - 1].b, f1, f2, g1, g2);
    A(2 * n - 1, 2 * n - 2) = g1, A(2 * n - 1, 2 * n - 1) = g2;  // ē'(L/2) = 0
    return A.lu().solve(rhs);
  }
  double particular(const Region& r) const { return r.damaged ? 0.0 : r.beta * kappa0; }
  double value(const std::vector<Region>& R, const Eigen::VectorXd& c, int k, double x) const {
    double f1, f2, g1, g2;
    basis(R[std::size_t(k)], l, x, f1, f2, g1, g2);
    return particular(R[std::size_t(k)]) + c(2 * k) * f1 + c(2 * k + 1) * f2;
  }
  // ∫ε dx over the half bar: βē in damaged regions (Simpson, fine), βκ0 elsewhere.
  double half_elongation(const std::vector<Region>& R, const Eigen::VectorXd& c) const {
    double u = 0.0;
    for (int k = 0; k < int(R.size()); ++k) {
      const Region& r = R[std::size_t(k)];
      if (!r.damaged) {
        u += r.beta * kappa0 * (r.b - r.a);
        continue;
      }
      const int n = 2000;
      const double h = (r.b - r.a) / n;
      double sum = value(R, c, k, r.a) + value(R, c, k, r.b);
      for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * value(R, c, k, r.a + i * h);
      u += r.beta * sum * h / 3.0;
    }
    return u;
  }
  double front_residual(double s, double xi) const {
    const auto R = regions(s, xi);
    return value(R, constants(R), xi <= 0.5 * W ? 0 : 1, xi) - kappa0;
  }
  // For a front ξ: the stress with ē(ξ) = κ0 above s_low. A damaged zone peaked at the centre
  // needs β > 1 there (cos profile), so the branch starts just above s = E(1 − α)κ0 and s grows
  // with ξ; the system has poles above the root, so the root is bracketed by steps growing
  // geometrically from s_low and refined by bisection.
  double stress_for_front(double xi, double s_low) const {
    double lo = s_low, step = 1e-10 * s_low, hi = lo + step;
    while (front_residual(hi, xi) < 0) lo = hi, step *= 2, hi = lo + step;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (front_residual(mid, xi) < 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  double elongation(double s, double xi) const {
    const auto R = regions(s, xi);
    return 2.0 * half_elongation(R, constants(R));
  }
  // Continuation along the front ξ until the elongation passes ΔL, then bisection on ξ.
  double centre_strain(double target) const {
    double xi = 0.01, s = stress_for_front(xi, (1 - alpha) * E * kappa0 * (1 + 1e-12));
    while (true) {
      const double xi_next = xi + 0.05, s_next = stress_for_front(xi_next, s);
      if (elongation(s_next, xi_next) > target) {
        double lo = xi, hi = xi_next, s_lo = s;
        for (int it = 0; it < 50; ++it) {
          const double mid = 0.5 * (lo + hi), s_mid = stress_for_front(mid, s_lo);
          if (elongation(s_mid, mid) > target) hi = mid;
          else lo = mid, s_lo = s_mid;
        }
        const auto R = regions(s_lo, lo);
        return value(R, constants(R), 0, 0.0);
      }
      xi = xi_next, s = s_next;
    }
  }
};

scene::Scene peerlings_scene(double element) {
  scene::Scene s = fem_scene("tuffeau", 1.0, 100.0, element, 0.0);
  material::Parameters& p = s.model.parameters;
  p.E = 20000, p.nu = 0.0, p.k = 1.0, p.a = 0.0, p.b = 0.0, p.kappa0 = 1e-4, p.theta = 1.0, p.kbar = 0.0;
  s.model.options.plasticity = false;
  s.model.options.driver = material::DamageDriver::total;
  s.model.options.strain_reference = material::StrainReference::initial;
  s.model.options.degradation = material::Degradation::linear;
  s.model.damage.model = scene::NonlocalModel::gradient;
  s.model.damage.length = 1.0;
  s.loading.contact = scene::PlatenContact::frictionless;
  s.fem->newton_tolerance = 1e-9;
  s.fem->max_iterations = 50;
  return s;
}

}  // namespace

// The analytic solution reproduces the published centre strains (Peerlings et al. 1996).
TEST(Fem, PeerlingsAnalyticSolutionMatchesThePublishedValues) {
  const PeerlingsBar bar;
  const double published[3][2] = {{0.01, 1.804702e-4}, {0.02, 1.027794e-3}, {0.05, 3.384597e-3}};
  for (const auto& [elongation, centre] : published) {
    const double e = bar.centre_strain(elongation);
    std::printf("analytic: Delta L = %.2f: ebar(0) = %.6e (published %.6e)\n", elongation, e, centre);
    EXPECT_NEAR(e / centre, 1.0, 1e-5);
  }
}

// The 2D strip (ν = 0, so plane strain is exactly 1D) against the analytic ē(0): the error falls
// under refinement at three meshes.
TEST(Fem, PeerlingsBarConvergesToTheAnalyticSolution) {
  const PeerlingsBar bar;
  const double elongation = 0.02, exact = bar.centre_strain(elongation);
  std::vector<double> errors;
  for (double h : {1.0, 0.5, 0.25}) {
    GradientDamageSolver solver(peerlings_scene(h), {.stiffness_scale = [](double, double y) {
                                                       return std::abs(y - 50.0) < 5.0 ? 0.9 : 1.0;
                                                     },
                                                     .mesh_distortion = 0.0});
    load(solver, elongation, 20);
    errors.push_back(std::abs(solver.nonlocal_strain_at(0.0, 50.0) / exact - 1.0));
    std::printf("h = %.2f: ebar(0) = %.6e, exact %.6e, error %.3e\n", h, solver.nonlocal_strain_at(0.0, 50.0), exact,
                errors.back());
  }
  const double order = std::log2(errors[1] / errors[2]);
  std::printf("observed orders %.2f, %.2f\n", std::log2(errors[0] / errors[1]), order);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_GT(order, 1.0);
  EXPECT_LT(errors[2], 0.01);
}

TEST(Fem, SceneWithoutFemSectionOrWithAnIntegralLengthIsAnInputError) {
  scene::Scene s = fem_scene("bentheim", 10e-3, 20e-3, 2e-3, -50e6);
  s.fem.reset();
  EXPECT_THROW(GradientDamageSolver{s}, scene::InputError);
  scene::Scene integral = fem_scene("bentheim", 10e-3, 20e-3, 2e-3, -50e6);
  integral.model.damage.model = scene::NonlocalModel::integral;
  integral.model.damage.length = 1e-3;
  EXPECT_THROW(GradientDamageSolver{integral}, scene::InputError);
}

namespace {

// A bar of length 10 in tension (2D strip, ν = 0) with exponential softening (a = 0.99, b = 50)
// and one weaker row of cells (E × 0.95) at mid-length (the row above the node nearest y = 5): mild enough that even the local model
// does not snap back at the finest mesh (b·κ0·L/h ≥ 1 for h ≥ 0.05).
scene::Scene softening_bar(double element, scene::NonlocalModel model) {
  scene::Scene s = peerlings_scene(element);
  s.geometry = {0.2, 10.0, std::nullopt};
  s.model.parameters.a = 0.99;
  s.model.parameters.b = 50.0;
  s.model.damage.model = model;
  s.model.damage.length = 0.5;
  s.fem->initial_step = 1e-5;  // of γ_a: 30 steps to the end
  s.fem->min_step = 1e-9;
  if (model == scene::NonlocalModel::local) s.model.damage.length.reset();
  return s;
}

// Equivalent width of the band, ∫(d − d_min) dy / (d_max − d_min), from the cell values: the
// damage every point takes before localisation is the background, not the band.
double damage_width(const GradientDamageSolver& solver) {
  const auto cells = solver.cell_samples();
  double integral = 0.0, peak = 0.0, floor = 1.0;
  for (const auto& c : cells) peak = std::max(peak, c.damage), floor = std::min(floor, c.damage);
  const double area = solver.width() * solver.height() / double(cells.size());
  for (const auto& c : cells) integral += (c.damage - floor) * area;
  return integral / solver.width() / (peak - floor);
}

}  // namespace

// The mesh dependence the paper cites, shown and then cured: past the peak (ΔL = 1.2e-3, mean
// strain 1.2 κ0), the local model's band is the weak row of cells (it shrinks with h), the
// gradient model's converges (< 5 % between the finest two of three meshes). The local model is
// run on coarser meshes: at h = 0.05 its band reaches d = 1 and the tangent becomes singular.
TEST(Fem, GradientDamageBandConvergesUnderRefinementWhileTheLocalOneShrinks) {
  for (auto model : {scene::NonlocalModel::local, scene::NonlocalModel::gradient}) {
    std::vector<double> widths;
    const bool local = model == scene::NonlocalModel::local;
    for (double h : local ? std::vector<double>{0.4, 0.2, 0.1} : std::vector<double>{0.2, 0.1, 0.05}) {
      const scene::Scene bar = softening_bar(h, model);
      const double weak = std::floor(5.0 / h + 1e-9) * h;  // the lower node of the weak row
      GradientDamageSolver solver(bar, {.stiffness_scale = [h, weak](double, double y) {
                                                             return y >= weak && y < weak + h ? 0.95 : 1.0;
                                                           },
                                                           .mesh_distortion = 0.0});
      load(solver, 1.2e-3, 48);
      widths.push_back(damage_width(solver));
      std::printf("%s, h = %.3f: damaged-zone width %.4f, max d %.3f\n", std::string(scene::to_string(model)).c_str(),
                  h, widths.back(), solver.measures().max_damage);
    }
    if (local) {
      EXPECT_LT(widths[2], 0.6 * widths[1]);
      EXPECT_LT(widths[1], 0.6 * widths[0]);
    } else {
      EXPECT_NEAR(widths[2] / widths[1], 1.0, 0.05);
      EXPECT_GT(widths[2], 0.5);  // of the order of l, not of h
    }
  }
}

// The energy a step dissipates (platen and confinement work minus the change of stored energy,
// Verhoosel et al. 2009) is zero in elastic steps, loading or unloading, and positive when
// Cam-Clay flows plastically.
TEST(Fem, StepDissipationIsZeroInElasticStepsAndPositiveInPlasticOnes) {
  scene::Scene s = fem_scene("bentheim", 4e-3, 8e-3, 1e-3, -250e6);
  elastic(s);
  GradientDamageSolver solver(s);
  // Each step moves the platen by 1e-6 m against about F = σ_c W: work of order |F|·1e-6 J/m.
  auto step = [&](double uy) {
    const fem::NewtonReport r = solver.solve(uy, 0.0);
    EXPECT_TRUE(r.converged) << r.failure;
    const double d = solver.step_dissipation();
    solver.commit();
    return d;
  };
  const double work = 250e6 * 4e-3 * 1e-6;
  const double loading = step(-2e-6), unloading = step(-1e-6);
  std::printf("elastic: dissipation %.3e (loading), %.3e (unloading) J/m against a step work of %.1e\n", loading,
              unloading, work);
  EXPECT_LT(std::abs(loading), 1e-9 * work);
  EXPECT_LT(std::abs(unloading), 1e-9 * work);

  scene::Scene p = fem_scene("bentheim", 4e-3, 8e-3, 1e-3, -250e6);
  p.model.damage.model = scene::NonlocalModel::none;
  p.model.options.damage = false;
  GradientDamageSolver plastic(p);
  double dissipated = 0.0, uy = 0.0;
  for (int k = 1; k <= 8; ++k) {  // to γ_a = 0.8 %, past yield
    uy = -1e-2 * 8e-3 * k / 8.0;
    ASSERT_TRUE(plastic.solve(uy, 0.0).converged);
    dissipated = plastic.step_dissipation();
    plastic.commit();
  }
  std::printf("plastic step: dissipation %.4e J/m\n", dissipated);
  EXPECT_GT(dissipated, 0.0);
}

// The first pair of a Newton's relative residuals (r_k, r_k+1), from the first correction on, that
// is not quadratic near the solution: r_k ≤ 1e-2 and r_k+1 above both 10 r_k² and the rounding
// floor 1e-9 (the iterations end near 1e-10); "" when there is none. A larger step may take more
// iterations before r_k is that small: the count is the step control's, the rate is the tangent's.
namespace {
std::string first_pair_not_quadratic(const std::vector<double>& residuals) {
  for (std::size_t k = 1; k + 1 < residuals.size(); ++k)
    if (residuals[k] <= 1e-2 && residuals[k + 1] > std::max(10.0 * residuals[k] * residuals[k], 1e-9))
      return std::to_string(residuals[k]) + " -> " + std::to_string(residuals[k + 1]);
  return "";
}
}  // namespace

// Peerlings' bar with exponential softening (a = 0.99, b = 1000): once damage grows, the
// dissipation control (bordered Newton on the energy each step dissipates) follows the bar past
// its peak with quadratic convergence, down to the target of 20 % of the peak force with no
// diagnostic (a path that stops at its minimum step fails). At these parameters displacement
// control passes the peak too (no snap-back), which gives the reference peak.
TEST(Fem, DissipationControlFollowsThePeerlingsBarPastItsPeak) {
  auto weak = [](double, double y) { return std::abs(y - 50.0) < 5.0 ? 0.9 : 1.0; };
  auto run = [&](scene::PathControl control) {
    scene::Scene s = peerlings_scene(1.0);
    s.model.parameters.a = 0.99;
    s.model.parameters.b = 1000.0;
    s.fem->control = control;
    s.fem->initial_step = 1e-6;  // of γ_a = −u/H: tension is negative
    s.fem->min_step = 1e-10;
    GradientDamageSolver solver(s, {.stiffness_scale = weak, .mesh_distortion = 0.0});
    double peak = 0.0, lowest_after_peak = INFINITY;
    int most_iterations_past_peak = 0;
    std::string not_quadratic;  // the first residual pair past the peak that is not
    fem::LoadPathState state = fem::load_path_start(solver, s);
    const fem::LoadPathResult path = fem::follow_load_path(solver, s, -3e-4, state, [&](const fem::NewtonReport& r, double, double) {
      const double force = solver.measures().axial_force;
      if (force >= peak) peak = force;
      else {
        lowest_after_peak = std::min(lowest_after_peak, force);
        most_iterations_past_peak = std::max(most_iterations_past_peak, r.iterations);
        if (not_quadratic.empty()) not_quadratic = first_pair_not_quadratic(r.residuals);
      }
      return force > 0.2 * peak;
    });
    std::printf("%s: peak %.5f, lowest force past it %.4f, at most %d Newton iterations there, %ld steps, %s\n",
                control == scene::PathControl::dissipation ? "dissipation" : "displacement", peak, lowest_after_peak,
                most_iterations_past_peak, state.steps, path.diagnostic.c_str());
    EXPECT_EQ(path.diagnostic, "") << (control == scene::PathControl::dissipation ? "dissipation" : "displacement");
    if (control == scene::PathControl::dissipation) {
      EXPECT_EQ(not_quadratic, "");
    }
    return std::tuple{peak, lowest_after_peak, most_iterations_past_peak};
  };
  const auto [peak_u, low_u, its_u] = run(scene::PathControl::displacement);
  const auto [peak_d, low_d, its_d] = run(scene::PathControl::dissipation);
  EXPECT_NEAR(peak_d / peak_u, 1.0, 1e-3);
  EXPECT_LE(low_d, 0.2 * peak_d);  // the path reached its target on the softening branch
  EXPECT_LE(low_u, 0.2 * peak_u);
  std::printf("most Newton iterations of a step past the peak: %d (displacement), %d (dissipation)\n", its_u, its_d);
}

namespace {

// The Peerlings bar past its peak under the dissipation control, with the viscous regularisation
// on (τ of the order of a step's Δt, so the Δt a path control keeps matters), stopped after
// `stop_after` steps.
scene::Scene viscous_softening_bar() {
  scene::Scene s = peerlings_scene(1.0);
  s.model.parameters.a = 0.99;
  s.model.parameters.b = 1000.0;
  s.fem->control = scene::PathControl::dissipation;
  s.fem->initial_step = 1e-5;
  s.fem->min_step = 1e-9;
  s.fem->viscous_time = 10.0;  // one step of 1e-5 takes Δt = 10 s
  return s;
}

Customisation weak_middle() {
  return {.stiffness_scale = [](double, double y) { return std::abs(y - 50.0) < 5.0 ? 0.9 : 1.0; },
          .mesh_distortion = 0.0};
}

// The axial force of every step from `state` until it has `last` steps.
std::vector<double> forces_until(GradientDamageSolver& solver, const scene::Scene& s, fem::LoadPathState& state,
                                 long last) {
  std::vector<double> forces;
  fem::follow_load_path(solver, s, -3e-4, state, [&](const fem::NewtonReport&, double, double) {
    forces.push_back(solver.measures().axial_force);
    return state.steps < last;
  });
  return forces;
}

}  // namespace

// A load path written to a checkpoint and read into a new solver continues as if it had never
// stopped: the same forces, bit for bit (the same operations on the same doubles), through the
// hand-over to the dissipation control, which the checkpoint falls after.
TEST(Fem, ACheckpointContinuesTheLoadPathBitForBit) {
  const scene::Scene s = viscous_softening_bar();
  const long stop = 16, last = 22;
  GradientDamageSolver reference(s, weak_middle());
  fem::LoadPathState whole = fem::load_path_start(reference, s);
  const std::vector<double> expected = forces_until(reference, s, whole, last);
  ASSERT_EQ(whole.steps, last);

  GradientDamageSolver first(s, weak_middle());
  fem::RunProgress progress;
  progress.path = fem::load_path_start(first, s);
  std::vector<double> forces = forces_until(first, s, progress.path, stop);
  ASSERT_EQ(progress.path.mode, scene::PathControl::dissipation) << "the checkpoint falls before the hand-over";
  const auto file = std::filesystem::temp_directory_path() / "crushband_fem_checkpoint_test";
  fem::write_checkpoint(file, s, first, progress);

  GradientDamageSolver resumed(s, weak_middle());
  fem::RunProgress read = fem::read_checkpoint(file, s, resumed);
  std::filesystem::remove(file);
  EXPECT_EQ(read.path.steps, stop);
  const std::vector<double> rest = forces_until(resumed, s, read.path, last);
  forces.insert(forces.end(), rest.begin(), rest.end());
  ASSERT_EQ(forces.size(), expected.size());
  for (std::size_t k = 0; k < forces.size(); ++k) EXPECT_EQ(forces[k], expected[k]) << "step " << k + 1;
  EXPECT_EQ(read.path.cuts, whole.cuts);
  EXPECT_EQ(read.path.newton_iterations, whole.newton_iterations);
  EXPECT_EQ(resumed.time(), reference.time()) << "the VTU's TIME restarts at the checkpoint";
}

// A step longer than the output interval writes one output; the next is due at the first multiple
// of the interval beyond it, not at each multiple it crossed (a VTU and a checkpoint every step
// until the schedule caught up).
TEST(Fem, TheOutputScheduleSkipsTheIntervalsALongStepCrossed) {
  fem::RunProgress p;
  p.next_output = 0.002;
  EXPECT_FALSE(p.output_due(0.0015, 0.002));
  EXPECT_TRUE(p.output_due(0.0105, 0.002));  // five intervals in one step
  EXPECT_NEAR(p.next_output, 0.012, 1e-15);
  EXPECT_FALSE(p.output_due(0.0106, 0.002));  // a short step after it
  EXPECT_TRUE(p.output_due(0.012 * (1.0 - 1e-12), 0.002));  // Σ Δγ_a a round-off below the multiple
  EXPECT_NEAR(p.next_output, 0.014, 1e-15);
}

// A checkpoint with a changed byte, a truncated one, one of another scene and one of an older
// format are input errors that say so.
TEST(Fem, ACorruptedOrForeignCheckpointIsRefused) {
  const scene::Scene s = fem_scene("bentheim", 10e-3, 20e-3, 2e-3, -50e6);
  GradientDamageSolver solver(s);
  const auto file = std::filesystem::temp_directory_path() / "crushband_fem_corrupted_test";
  auto message = [&](const scene::Scene& scene) {
    try {
      fem::read_checkpoint(file, scene, solver);
    } catch (const scene::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  fem::write_checkpoint(file, s, solver, {});
  const auto size = std::filesystem::file_size(file);
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(std::streamoff(size / 2));
    f.put('\x5a');
  }
  EXPECT_NE(message(s).find("corrupted checkpoint (CRC-32 mismatch)"), std::string::npos) << message(s);
  std::filesystem::resize_file(file, size - 8);
  EXPECT_NE(message(s).find("corrupted checkpoint"), std::string::npos) << message(s);
  fem::write_checkpoint(file, s, solver, {});
  scene::Scene other = s;
  other.text = "another scene";
  EXPECT_NE(message(other).find("checkpoint written for another scene"), std::string::npos) << message(other);
  EXPECT_EQ(message(s), "accepted");
  {  // the same checkpoint under the header of format 4 (the history in the serial mesh's cell order)
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    bytes.replace(bytes.find("checkpoint 5"), 12, "checkpoint 4");
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  }
  EXPECT_NE(message(s).find("a checkpoint of format 'crushband FEM checkpoint 4', which this build (format "
                            "'crushband FEM checkpoint 5') does not read"),
            std::string::npos)
      << message(s);
  std::filesystem::remove(file);
}

// `--threads 0` takes the cores the process may run on: mpirun binds each process to one core (N ≤
// 2), and deal.II's own count (the machine's cores) would then start threads that share it. The
// binding to one core tells the two apart on any machine of two or more cores (CI's has two).
TEST(Fem, TheDefaultThreadsAreTheCoresTheProcessIsBoundTo) {
  cpu_set_t all;
  ASSERT_EQ(sched_getaffinity(0, sizeof all, &all), 0);
  cpu_set_t one;
  CPU_ZERO(&one);
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &all)) {
      CPU_SET(cpu, &one);
      break;
    }
  ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
  const unsigned bound_to_one = crushband::fem::set_threads(0);
  ASSERT_EQ(sched_setaffinity(0, sizeof all, &all), 0);
  EXPECT_EQ(bound_to_one, 1u);
  EXPECT_EQ(crushband::fem::set_threads(3), 3u);  // asked for: as many as asked
  EXPECT_EQ(crushband::fem::set_threads(0), unsigned(CPU_COUNT(&all)));
}
