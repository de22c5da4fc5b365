// The SPH solver (docs/model.md §3–4) on small specimens: invariants (rest under matching
// confinement, energy, momentum, mirror symmetry), continuity and objectivity under prescribed
// motion, the elastic plane-strain stiffness, platen force balance, localisation in the neck,
// resume, and the instability diagnostics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>

#include "crushband/material/presets.hpp"
#include "crushband/sph/solver.hpp"
#include "solver_support.hpp"

using namespace crushband;
using sph::Solver;
using namespace sph::testing;

namespace {

// The notched Bentheim specimen of the paper at Δ = 1 mm, platen at 2 m/s.
scene::Scene coarse_bentheim(scene::NonlocalModel model) {
  scene::Scene s = block("bentheim", 1e-3, 18, 38, -250e6);
  s.geometry = {18.4e-3, 38.1e-3, scene::Notch{2e-3, 2e-3}};
  s.model.damage.model = model;
  s.loading.platen_speed = 2.0;
  s.loading.final_strain = 0.016;
  return s;
}

double max_speed(const Solver& s) {
  double v = 0.0;
  for (int i = 0; i < int(s.particles().domain); ++i) v = std::max(v, s.particles().v.col(i).norm());
  return v;
}

double energy(const Solver& s) {
  const sph::Measures m = s.measures();
  return m.kinetic_energy + m.internal_work;
}

// Index of each domain particle's mirror image x → −x (the lattice is symmetric about x = 0).
std::vector<int> mirror_partners(const sph::Particles& p, double delta) {
  std::vector<int> partner(std::size_t(p.domain), -1);
  for (int i = 0; i < int(p.domain); ++i)
    for (int j = 0; j < int(p.domain); ++j)
      if (std::abs(p.x(0, i) + p.x(0, j)) < 1e-6 * delta && std::abs(p.x(1, i) - p.x(1, j)) < 1e-6 * delta)
        partner[std::size_t(i)] = j;
  return partner;
}

// The free-free axial mode of a free body, v_y = v0 cos(π y/H), over 10 periods: the worst drift of
// E_kin + W_int + W_visc from its start, whether the viscous work only grew, and its final value.
struct Drift {
  double worst = 0.0, viscous_work = 0.0, initial = 0.0;
  bool viscous_work_grows = true;
};
Drift oscillation_drift(bool viscous, double courant) {
  scene::Scene sc = elastic_block(8, 24);
  sc.sph->courant = courant;
  if (!viscous) sc.sph->viscosity_alpha = sc.sph->viscosity_beta = 0.0;
  Solver s(sc, sph::generate_specimen(sc.geometry, sc.sph->spacing, 0));
  const double H = s.specimen().height;
  for (int i = 0; i < int(s.particles().domain); ++i)
    s.velocities()(1, i) = 0.05 * std::cos(std::numbers::pi * s.particles().x(1, i) / H);
  Drift d;
  d.initial = energy(s);
  const long steps = long(10 * 2 * H / s.wave_speed() / s.time_step());
  for (long k = 0; k < steps; ++k) {
    s.step();
    const sph::Measures m = s.measures();
    d.worst = std::max(d.worst, std::abs(energy(s) + m.viscous_work - d.initial) / d.initial);
    d.viscous_work_grows = d.viscous_work_grows && m.viscous_work >= d.viscous_work;
    d.viscous_work = m.viscous_work;
  }
  return d;
}

}  // namespace

TEST(Solver, TimeStepAndWaveSpeed) {
  const Solver s(block("bentheim", 0.5e-3, 10, 20, -250e6));
  const auto p = *material::preset("bentheim");
  EXPECT_NEAR(s.wave_speed(), std::sqrt(p.E / p.rho0), 1e-12 * s.wave_speed());
  EXPECT_NEAR(s.time_step(), 0.1 * 0.75e-3 / s.wave_speed(), 1e-20);  // Δt = C0 h / c_s
}

// σ = σ_c·1 under confinement σ_c between fixed plates stays at rest (docs/model.md §3): bonded and
// frictionless, with damage and plasticity on and a V-notch (free surfaces of every orientation).
TEST(Solver, PrestressedSpecimenUnderMatchingConfinementStaysAtRest) {
  for (auto contact : {scene::PlatenContact::bonded, scene::PlatenContact::frictionless}) {
    scene::Scene sc = block("bentheim", 0.5e-3, 12, 24, -250e6);
    sc.geometry.notch = scene::Notch{2e-3, 1.5e-3};
    sc.loading.contact = contact;
    Solver s(sc);
    s.hold_platens();
    for (int k = 0; k < 2000; ++k) s.step();
    EXPECT_LT(max_speed(s), 1e-6 * s.wave_speed());
    EXPECT_NEAR(s.measures().differential_stress, 0.0, 1e-9 * 250e6);
    std::printf("at rest after 2000 steps (%s): max |v| = %.3e m/s = %.3e c_s\n",
                contact == scene::PlatenContact::bonded ? "bonded" : "frictionless", max_speed(s),
                max_speed(s) / s.wave_speed());
  }
}

// Frictionless platens, no confinement, elastic: uniaxial plane strain, F/W = −E/(1 − ν²)·γ_a.
// The platen contact and the truncated kernel at the lateral edges are boundary layers of a few
// particles, so the slope converges at first order in Δ/L (measured 18.7 %, 10.0 %, 5.0 % low at
// 6×12, 12×24, 24×48 with the kernel correction): the test checks the order on 6×12 and 12×24
// and that the Richardson extrapolation is E/(1 − ν²) to 2 %. Each run spans ≈ 50 periods;
// the slope is fitted over the second half of the curve.
TEST(Solver, ElasticPlaneStrainStiffnessConvergesAndPlatenForcesBalance) {
  const double expected = -1e9 / (1.0 - 0.25 * 0.25);
  std::vector<double> error;
  for (long ny : {12L, 24L}) {
    scene::Scene sc = elastic_block(ny / 2, ny);
    sc.loading.contact = scene::PlatenContact::frictionless;
    sc.sph->kernel_correction = true;
    sc.loading.platen_speed = 0.01 * double(ny) / 20.0;
    sc.loading.final_strain = 1e-3;
    Solver s(sc);
    // Least-squares slopes of the top and the bottom platen stress against γ_a.
    double sx = 0, sxx = 0, st = 0, sxt = 0, sb = 0, sxb = 0;
    int n = 0;
    while (!s.finished()) {
      s.step();
      const sph::Measures m = s.measures();
      if (m.axial_strain > 0.5e-3 && s.step_count() % 20 == 0) {
        const double width = s.specimen().width;
        sx += m.axial_strain, sxx += m.axial_strain * m.axial_strain, ++n;
        st += m.axial_stress, sxt += m.axial_strain * m.axial_stress;
        sb += m.bottom_force / width, sxb += m.axial_strain * m.bottom_force / width;
      }
    }
    const double slope = (n * sxt - sx * st) / (n * sxx - sx * sx);
    const double bottom = (n * sxb - sx * sb) / (n * sxx - sx * sx);
    error.push_back(1.0 - slope / expected);
    std::printf("%ld rows: slope %.5e against %.5e (%.2f %% low); bottom platen slope %.5e; Ekin/Wext %.2e\n", ny,
                slope, expected, 100 * error.back(), bottom, s.measures().quasi_static);
    EXPECT_NEAR(bottom / slope, 1.0, 1e-3);  // quasi-static: top and bottom platen forces agree
  }
  const double order = std::log2(error[0] / error[1]);
  std::printf("observed order %.2f, Richardson slope %.4f of E/(1 - nu^2)\n", order, 1.0 - (2 * error[1] - error[0]));
  EXPECT_NEAR(order, 1.0, 0.3);
  EXPECT_NEAR(2 * error[1] - error[0], 0.0, 0.02);
}

// The free-free axial mode: without viscosity E_kin + W_int is conserved, with it the viscous work
// only grows and E_kin + W_int + W_visc is conserved, up to the O(Δt) error of the symplectic Euler
// step: the drift over 10 periods is first order (measured 9.5e-3, 4.7e-3, 2.4e-3 at C0 = 0.1,
// 0.05, 0.025, inviscid). So the test halves C0: the drift must halve (ratio 2 ± 0.2) and its
// extrapolation to Δt → 0 stay below 1e-3 (measured 3e-5): a term missing from the account would
// not vanish with Δt. (Between fixed platens the extrapolated dummy stress does work of its own:
// measured in the note and in patch_test.cpp, not asserted here.)
TEST(Solver, ElasticOscillationEnergy) {
  for (bool viscous : {false, true}) {
    const Drift coarse = oscillation_drift(viscous, 0.1), fine = oscillation_drift(viscous, 0.05);
    std::printf("%s: worst energy drift %.3e at C0 = 0.1, %.3e at 0.05 (extrapolated %.1e); "
                "viscous work %.3e of %.3e J/m\n",
                viscous ? "viscous" : "inviscid", coarse.worst, fine.worst, 2 * fine.worst - coarse.worst,
                coarse.viscous_work, coarse.initial);
    EXPECT_NEAR(coarse.worst / fine.worst, 2.0, 0.2);
    EXPECT_LT(std::abs(2 * fine.worst - coarse.worst), 1e-3);
    EXPECT_TRUE(coarse.viscous_work_grows && fine.viscous_work_grows);
    if (viscous) {
      EXPECT_GT(coarse.viscous_work, 1e-4 * coarse.initial);
    } else {
      EXPECT_EQ(coarse.viscous_work, 0.0);
    }
  }
}

// A free body (no platens) with random velocities: Σ m v is conserved to round-off, because
// every pair force is antisymmetric to the bit.
TEST(Solver, FreeBodyConservesLinearMomentum) {
  scene::Scene sc = elastic_block(12, 12);
  Solver s(sc, sph::generate_specimen(sc.geometry, sc.sph->spacing, 0));
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < int(s.particles().domain); ++i)
    s.velocities().col(i) = Eigen::Vector2d(normal(random), normal(random));
  auto momentum = [&] {
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (int i = 0; i < int(s.particles().domain); ++i) p += s.particles().mass[i] * s.particles().v.col(i);
    return p;
  };
  double scale = 0.0;
  for (int i = 0; i < int(s.particles().domain); ++i) scale += s.particles().mass[i] * s.particles().v.col(i).norm();
  const Eigen::Vector2d p0 = momentum();
  for (int k = 0; k < 500; ++k) s.step();
  EXPECT_LT((momentum() - p0).norm(), 1e-13 * scale);
}

// A left-right symmetric notched specimen stays symmetric through yield, up to γ_a = 1 % (damage
// has not started there). Beyond, crushing softening amplifies the round-off of the neighbour-sum order (1e-17 m
// at 1.0 %, 1e-6 m at 1.2 %): the symmetric solution is unstable there, which the test reports.
TEST(Solver, SymmetricSceneStaysSymmetric) {
  scene::Scene sc = coarse_bentheim(scene::NonlocalModel::integral);
  sc.loading.final_strain = 0.010;
  Solver s(sc);
  const std::vector<int> partner = mirror_partners(s.particles(), 1e-3);
  while (!s.finished()) s.step();
  const sph::Particles& p = s.particles();
  double position = 0.0, plastic = 0.0, largest = 0.0, damage = 0.0;
  for (int i = 0; i < int(p.domain); ++i) {
    const int j = partner[std::size_t(i)];
    ASSERT_GE(j, 0);
    position = std::max(position, std::abs(p.x(0, i) + p.x(0, j)) + std::abs(p.x(1, i) - p.x(1, j)));
    plastic = std::max(plastic, std::abs(p.state[i].accumulated_plastic_strain - p.state[j].accumulated_plastic_strain));
    largest = std::max(largest, p.state[i].accumulated_plastic_strain);
    damage = std::max(damage, p.state[i].damage);
  }
  std::printf("mirror mismatch: position %.2e m, eps_acc^p %.2e of max %.3e, max d %.3e\n", position, plastic, largest,
              damage);
  EXPECT_GT(largest, 0.0);  // it did yield
  EXPECT_EQ(damage, 0.0);   // and damage has not started (measured: max d = 0)
  EXPECT_LT(position, 1e-8 * sc.geometry.width);
  EXPECT_LT(plastic, 1e-8 * largest);
}

// Under the default damage reading both nonlocal forms put the largest ε_acc^p in the neck: at
// mid-height within the notch opening, and at most h outside the notch tips (measured: at the tips).
TEST(Solver, IntegralAndGradientDamageLocaliseInTheNeck) {
  for (auto model : {scene::NonlocalModel::integral, scene::NonlocalModel::gradient}) {
    Solver s(coarse_bentheim(model));
    while (!s.finished()) s.step();
    const sph::Particles& p = s.particles();
    int peak = 0;
    for (int i = 0; i < int(p.domain); ++i)
      if (p.state[i].accumulated_plastic_strain > p.state[peak].accumulated_plastic_strain) peak = i;
    const double mid = 0.5 * s.specimen().height, half_neck = 0.5 * s.specimen().width - 2e-3;
    std::printf("%s: max eps_acc^p %.4f at (%.2f, %.2f) mm, neck |y - %.2f| <= 1 mm, |x| <= %.2f mm\n",
                std::string(scene::to_string(model)).c_str(), p.state[peak].accumulated_plastic_strain,
                1e3 * p.x(0, peak), 1e3 * p.x(1, peak), 1e3 * mid, 1e3 * half_neck);
    EXPECT_GT(p.state[peak].damage, 0.0);
    EXPECT_LE(std::abs(p.x(1, peak) - mid), 1e-3 + 1e-9);
    EXPECT_LE(std::abs(p.x(0, peak)), half_neck + s.smoothing_length());
  }
}

// Interrupt after 300 steps, resume from the checkpoint, and the state after 500 steps is the
// uninterrupted one to the bit (same threads).
TEST(Solver, ResumeFromCheckpointReproducesTheUninterruptedRun) {
  scene::Scene sc = coarse_bentheim(scene::NonlocalModel::integral);
  sc.loading.platen_speed = 20.0;  // reach plasticity within a few hundred steps
  Solver straight(sc), first(sc);
  for (int k = 0; k < 500; ++k) straight.step();
  for (int k = 0; k < 300; ++k) first.step();
  const auto file = std::filesystem::temp_directory_path() / "crushband_resume_test.h5";
  first.write_checkpoint(file);
  Solver resumed(sc);
  resumed.read_checkpoint(file);
  for (int k = 0; k < 200; ++k) resumed.step();
  std::filesystem::remove(file);
  EXPECT_EQ(resumed.step_count(), straight.step_count());
  EXPECT_EQ((resumed.particles().x - straight.particles().x).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((resumed.particles().v - straight.particles().v).cwiseAbs().maxCoeff(), 0.0);
  double plastic = 0.0;
  for (int i = 0; i < int(straight.particles().domain); ++i) {
    EXPECT_EQ(resumed.particles().state[i].accumulated_plastic_strain,
              straight.particles().state[i].accumulated_plastic_strain);
    plastic = std::max(plastic, straight.particles().state[i].accumulated_plastic_strain);
  }
  EXPECT_GT(plastic, 0.0);
  EXPECT_EQ(resumed.measures().external_work, straight.measures().external_work);
  scene::Scene other = sc;
  other.text += " changed";
  Solver wrong(other);
  first.write_checkpoint(file);
  EXPECT_THROW(wrong.read_checkpoint(file), std::runtime_error);
  std::filesystem::remove(file);
}

// Uniform compression v = −ε̇ (x − c) imposed on a free body: the interior density follows the
// volume change, ρ/ρ0 = V0/V, with V/V0 from the distances between interior particles 4Δ apart
// (a uniform scaling there). Two errors: the explicit update of ρ, ∝ 1/steps, and the free-surface
// forces, which move x by a·Δt² beyond the prescribed v that ρ̇ sees, ∝ steps (measured 0.24 %,
// 0.05 %, 12.7 % of the change at 20, 50, 1000 steps for 1 % shortening each way). At 50 steps the
// bound is 1 % of the change ρ/ρ0 − 1 ≈ 2 %; a flipped sign of ρ̇ is off by 200 %.
TEST(Solver, DensityFollowsTheVolumeUnderUniformCompression) {
  scene::Scene sc = elastic_block(12, 12);
  Solver s(sc, sph::generate_specimen(sc.geometry, sc.sph->spacing, 0));
  const sph::Particles& p = s.particles();
  const double delta = sc.sph->spacing, mid = 0.5 * s.specimen().height;
  const int left = nearest(p, {-2.5 * delta, mid}), right = nearest(p, {1.5 * delta, mid});
  const int low = nearest(p, {-0.5 * delta, mid - 2.5 * delta}), high = nearest(p, {-0.5 * delta, mid + 1.5 * delta});
  const int centre = nearest(p, {-0.5 * delta, mid - 0.5 * delta});
  auto area = [&] { return (p.x(0, right) - p.x(0, left)) * (p.x(1, high) - p.x(1, low)); };
  const double area0 = area(), rho0 = p.rho[centre];
  const double rate = 0.01 / (50 * s.time_step());  // 1 % shortening each way over 50 steps
  prescribe(s, 50, [&](const Eigen::Vector2d& r) { return Eigen::Vector2d(-rate * r); });
  const double expected = area0 / area() - 1.0, measured = p.rho[centre] / rho0 - 1.0;
  std::printf("rho/rho0 - 1 = %.6e, V0/V - 1 = %.6e (%.3f %% apart)\n", measured, expected,
              100 * (measured / expected - 1.0));
  EXPECT_GT(expected, 0.019);  // it was compressed
  EXPECT_NEAR(measured / expected, 1.0, 0.01);
}

// Objectivity (docs/model.md §3): a free body given a deviatoric stress by pure shear, then spun
// rigidly through a quarter turn, v = ω × (x − c). With the kernel correction L is exact for these
// linear fields, so the stress changes only by the objective rotation T ← QTQᵀ, Q orthogonal:
// p and q are kept to round-off (~1e-16 a step over 1571 steps). The step angle 2·atan(θ/2) =
// θ − θ³/12 lags θ = ωΔt = 1e-3 by 8e-11, 1.3e-7 rad over the turn, so σ − Q(angle)σ0Qᵀ ≈
// 2·1.3e-7·q0 (a deviator turned by δ moves by 2δ of its norm). The secant form recomputes σ from
// the rotated εᵉ; the incremental one carries σ itself, so both are spun.
namespace {
void spin_keeps_the_stress_invariants(material::StressForm form) {
  scene::Scene sc = elastic_block(12, 12);
  sc.sph->kernel_correction = true;
  sc.model.options.stress_form = form;
  Solver s(sc, sph::generate_specimen(sc.geometry, sc.sph->spacing, 0));
  const double shear = 1e-3 / (200 * s.time_step());  // ε_xx = −ε_yy = 1e-3 over 200 steps
  prescribe(s, 200, [&](const Eigen::Vector2d& r) { return Eigen::Vector2d(shear * r.x(), -shear * r.y()); });
  const sph::Particles& p = s.particles();
  const std::vector<material::Tensor2> before = p.stress;
  const double omega = 1e-3 / s.time_step(), turn = 0.5 * std::numbers::pi;
  const long steps = std::lround(turn / (omega * s.time_step()));
  prescribe(s, steps, [&](const Eigen::Vector2d& r) { return Eigen::Vector2d(-omega * r.y(), omega * r.x()); });
  const double angle = omega * s.time_step() * double(steps);
  material::Tensor2 Q = material::Tensor2::Identity();
  Q.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(angle).toRotationMatrix();
  double pressure = 0.0, von_mises = 0.0, rotated = 0.0, q0 = 0.0;
  for (int i = 0; i < int(p.domain); ++i) {
    const material::Tensor2& s0 = before[std::size_t(i)];
    q0 = std::max(q0, material::von_mises(s0));
    pressure = std::max(pressure, std::abs(material::mean(p.stress[i]) - material::mean(s0)));
    von_mises = std::max(von_mises, std::abs(material::von_mises(p.stress[i]) - material::von_mises(s0)));
    rotated = std::max(rotated, (p.stress[i] - Q * s0 * Q.transpose()).norm());
  }
  std::printf("%s: after %.4f rad in %ld steps, of q0 = %.4e Pa: |dp| %.2e, |dq| %.2e, |sigma - Q sigma0 Q^T| %.2e\n",
              std::string(material::to_string(form)).c_str(), angle, steps, q0, pressure / q0, von_mises / q0,
              rotated / q0);
  EXPECT_GT(q0, 1e6);  // a deviatoric stress, 2G·2e-3 ≈ 1.4 MPa in the von Mises norm
  EXPECT_LT(pressure, 1e-11 * q0);
  EXPECT_LT(von_mises, 1e-11 * q0);
  EXPECT_LT(rotated, 1e-6 * q0);
}
}  // namespace

TEST(Solver, RigidSpinRotatesTheStressObjectively) {
  spin_keeps_the_stress_invariants(material::StressForm::secant);
  spin_keeps_the_stress_invariants(material::StressForm::incremental);
}

TEST(Solver, NonFiniteVelocityStopsWithStepParticleAndQuantity) {
  Solver s(elastic_block(6, 6));
  s.velocities()(0, 4) = NAN;
  try {
    s.step();
    FAIL() << "no instability reported";
  } catch (const sph::Instability& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("step 0, particle"), std::string::npos) << what;
    EXPECT_NE(what.find("non-finite"), std::string::npos) << what;
  }
}

TEST(Solver, ParticleLeavingTheDomainStops) {
  Solver s(elastic_block(6, 6));
  s.velocities()(0, 3) = 1e7;  // 1.5 m in one step
  try {
    s.step();
    FAIL() << "no instability reported";
  } catch (const sph::Instability& e) {
    EXPECT_NE(std::string(e.what()).find("particle 3 at"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("left the domain"), std::string::npos) << e.what();
  }
}

TEST(Solver, SceneWithoutSphSectionIsAnInputError) {
  scene::Scene sc = elastic_block(4, 4);
  sc.sph.reset();
  EXPECT_THROW(Solver{sc}, scene::InputError);
}
