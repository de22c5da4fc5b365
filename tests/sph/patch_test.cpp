// Patch tests of the SPH phases (docs/model.md §3) on a free body: the velocity gradient of a
// linear velocity field, continuity against tr L, and the momentum balance of a uniform stress;
// and the energy balance with dissipation through yield and damage between bonded platens.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "crushband/material/damage.hpp"
#include "crushband/sph/solver.hpp"
#include "solver_support.hpp"

using namespace crushband;
using sph::Solver;
using namespace sph::testing;

namespace {

// The scene's block without platens: every face is a free surface.
Solver free_body(const scene::Scene& sc) { return Solver(sc, sph::generate_specimen(sc.geometry, sc.sph->spacing, 0)); }

// Distance of domain particle i from the nearest lateral face and from the nearest top/bottom face.
double lateral_depth(const Solver& s, int i) { return 0.5 * s.specimen().width - std::abs(s.particles().x(0, i)); }
double vertical_depth(const Solver& s, int i) {
  const double y = s.particles().x(1, i);
  return std::min(y, s.specimen().height - y);
}
// Farther than the kernel support 2h from every face: the neighbourhood is a complete lattice.
bool interior(const Solver& s, int i) {
  return std::min(lateral_depth(s, i), vertical_depth(s, i)) > 2.0 * s.smoothing_length();
}

// One step of the 12 × 12 free body with the velocity v = A·(x − c) prescribed at its start; L, ρ̇ and
// the acceleration the solver keeps are then those of this field on the undeformed lattice.
void step_linear_field(Solver& s, const Eigen::Matrix2d& A) {
  prescribe(s, 1, [&](const Eigen::Vector2d& r) { return Eigen::Vector2d(A * r); });
}

// A general velocity gradient (no symmetry, nonzero trace) of order one, times the rate.
Eigen::Matrix2d general_gradient(double rate) { return rate * (Eigen::Matrix2d() << -0.6, -0.7, 1.1, -0.2).finished(); }

// Ψ − Ψ0 − σ_c tr(εᵉ − εᵉ0) per unit volume, Ψ = ½f(d)εᵉ:Cᵉ:εᵉ: the density of Measures::elastic_energy,
// recomputed here from the material library.
double stored_energy_density(const scene::Scene& sc, const material::State& s) {
  const material::Parameters& p = sc.model.parameters;
  auto norm = [&](const material::Tensor2& e) {
    const material::Tensor2 dev = e - e.trace() / 3.0 * material::Tensor2::Identity();
    return material::bulk_modulus(p) * e.trace() * e.trace() + 2.0 * material::shear_modulus(p) * dev.squaredNorm();
  };
  const double f = material::stiffness_factor(p, sc.model.options.degradation, s.damage);
  return 0.5 * (f * norm(s.elastic_strain) - norm(s.initial_elastic_strain)) -
         sc.loading.confining * (s.elastic_strain - s.initial_elastic_strain).trace();
}

// What a step starts from: positions, velocities, densities of all particles.
struct StepStart {
  sph::Positions<2> x, v;
  std::vector<double> rho;
};

// The pair power that W_int does not see (derivation at the test below), over the step that started
// at n, inviscid: with A = (σ − σ_c·1)/ρ², Σ_{i∈Ω} Σ_j m_i m_j [(ρ_i/ρ_j − 1)(v_i − v_j)·A_i
// + [j dummy](v_j − v_i)·A_j]·∇_iW_ij, at x_n, v_n, ρ_n and the stresses the momentum phase used.
double unaccounted_pair_power(const Solver& s, const StepStart& n) {
  const sph::Particles& p = s.particles();
  const sph::WendlandC2<2> kernel(s.smoothing_length());
  const double sigma_c = s.scene().loading.confining;
  auto excess = [&](int k) {
    return Eigen::Matrix2d((p.stress[k].topLeftCorner<2, 2>() - sigma_c * Eigen::Matrix2d::Identity()) /
                           (n.rho[k] * n.rho[k]));
  };
  double power = 0.0;
  for (int i = 0; i < int(p.domain); ++i) {
    const Eigen::Matrix2d Ai = excess(i);
    for (int j = 0; j < int(p.x.cols()); ++j) {
      const Eigen::Vector2d xij = n.x.col(i) - n.x.col(j);
      if (j == i || xij.norm() >= kernel.support()) continue;
      const Eigen::Vector2d g = kernel.gradient(xij), vij = n.v.col(i) - n.v.col(j);
      double term = (n.rho[i] / n.rho[j] - 1.0) * vij.dot(Ai * g);
      if (j >= p.domain) term -= vij.dot(excess(j) * g);
      power += p.mass[i] * p.mass[j] * term;
    }
  }
  return power;
}

}  // namespace

// With the kernel correction L_i = [Σ V_j (v_j − v_i) ⊗ ∇W][Σ V_j (x_j − x_i) ⊗ ∇W]⁻¹ = A·M·M⁻¹ for
// v = A·x, at every particle: edges and corners included. Round-off: ~28 neighbour terms of relative
// error ε each, v_i − v_j loses log10(|x|/Δ) ≈ 1 digit, cond(M) ≤ 3 at corners: ≈ 1e-13, bound 1e-12.
// Without it L = A·M with M the lattice moment, isotropic in the interior (M = c·1, c − 1 the lattice
// quadrature error of the Wendland C2 at h = 1.5Δ, −2.6e-3) but about half missing at a free face.
TEST(SolverPatch, LinearVelocityFieldGivesTheExactVelocityGradient) {
  for (bool correction : {true, false}) {
    scene::Scene sc = elastic_block(12, 12);
    sc.sph->kernel_correction = correction;
    Solver s = free_body(sc);
    const Eigen::Matrix2d A = general_gradient(1e-6 / s.time_step());
    step_linear_field(s, A);
    double inner = 0.0, edge = 0.0, anisotropy = 0.0, moment = 0.0;
    for (int i = 0; i < int(s.particles().domain); ++i) {
      const Eigen::Matrix2d& L = s.particles().velocity_gradient[i];
      const double error = (L - A).norm() / A.norm();
      if (!interior(s, i)) {
        edge = std::max(edge, error);
        continue;
      }
      inner = std::max(inner, error);
      const Eigen::Matrix2d M = A.inverse() * L;
      moment = M.trace() / 2.0;
      anisotropy = std::max(anisotropy, (M - moment * Eigen::Matrix2d::Identity()).norm());
    }
    std::printf("correction %s: |L - A|/|A| interior %.2e, at the faces %.2e; interior A^-1 L = %.6f 1 + %.1e\n",
                correction ? "on" : "off", inner, edge, moment, anisotropy);
    if (correction) {
      EXPECT_LT(inner, 1e-12);
      EXPECT_LT(edge, 1e-12);
    } else {
      EXPECT_LT(anisotropy, 1e-12);
      EXPECT_NEAR(moment, 1.0, 5e-3);
      EXPECT_GT(edge, 0.1);  // the truncated kernel: the test sees what the correction mends
    }
  }
}

// ρ̇_i = Σ_j m_j (v_i − v_j)·∇_iW_ij and L_i = Σ_j V_j (v_j − v_i) ⊗ ∇_iW_ij (uncorrected) at a uniform
// density give ρ̇_i = −ρ_i tr L_i at every particle, for any velocity field: the same sums, so to
// round-off (bound 1e-12 of ρ|A|, as above). In the interior tr L = c tr A with the lattice moment c
// of the test above: compression raises ρ. A flipped continuity sign is off by 2ρ tr L.
TEST(SolverPatch, ContinuityIsTheTraceOfTheVelocityGradient) {
  Solver s = free_body(elastic_block(12, 12));
  const Eigen::Matrix2d A = general_gradient(1e-6 / s.time_step());
  step_linear_field(s, A);
  const sph::Particles& p = s.particles();
  const double rho = p.mass[0] / (s.specimen().spacing * s.specimen().spacing);  // at the step's start
  double mismatch = 0.0, interior_rate = 0.0;
  for (int i = 0; i < int(p.domain); ++i) {
    const double rate = p.drho[i], expected = -rho * p.velocity_gradient[i].trace();
    mismatch = std::max(mismatch, std::abs(rate - expected) / (rho * A.norm()));
    if (interior(s, i)) interior_rate = std::max(interior_rate, std::abs(rate / (-rho * A.trace()) - 1.0));
  }
  std::printf("|drho + rho tr L| <= %.2e rho|A|; interior drho/(-rho tr A) - 1 within %.2e\n", mismatch,
              interior_rate);
  EXPECT_LT(mismatch, 1e-12);
  EXPECT_LT(interior_rate, 5e-3);
}

// A uniform stress σ = σ_c·1 + S, made in one step of v = A·x with the kernel correction (L = A at every
// particle, so S = Cᵉ:sym(A)Δt everywhere), on the undeformed lattice at uniform ρ, inviscid: with a
// complete neighbourhood Σ_j ∇_iW_ij = 0 by the lattice's point symmetry, so a_i = 0 to round-off.
// Its scale: ~28 terms m_j(σ_i/ρ² + σ_j/ρ²)∇W of size ≲ 0.3|σ|/(ρh) each, with relative error ε|σ|: a
// few 1e-15 |σ|/(ρh); bound 1e-13. Under uniaxial stress, S·n = 0 and σ·n = σ_c n on the lateral
// faces: only the confinement acts there, so the σ_c shift must leave them at rest as well
// (without it, a_x ≈ σ_c/(ρh) at the lateral faces).
TEST(SolverPatch, UniformStressGivesNoAccelerationAwayFromLoadedFaces) {
  // The step's strain 1e-3 makes S ≈ 1 MPa beside σ_c = −10 MPa.
  const double nu = elastic_block(1, 1).model.parameters.nu, strain = 1e-3;
  const Eigen::Matrix2d uniaxial = Eigen::Vector2d(nu / (1.0 - nu), -1.0).asDiagonal();  // σ_xx = σ_c
  for (const Eigen::Matrix2d& shape : {general_gradient(1.0), uniaxial}) {
    scene::Scene sc = elastic_block(12, 12);
    sc.loading.confining = -10e6;
    sc.sph->kernel_correction = true;
    sc.sph->viscosity_alpha = sc.sph->viscosity_beta = 0.0;
    Solver s = free_body(sc);
    step_linear_field(s, shape * (strain / s.time_step()));
    const sph::Particles& p = s.particles();
    double sigma = 0.0, spread = 0.0;
    for (int i = 0; i < int(p.domain); ++i) {
      sigma = std::max(sigma, p.stress[i].cwiseAbs().maxCoeff());
      spread = std::max(spread, (p.stress[i] - p.stress[0]).cwiseAbs().maxCoeff());
    }
    const double scale = sigma / (p.rho[0] * s.smoothing_length());
    double inner = 0.0, lateral = 0.0;
    for (int i = 0; i < int(p.domain); ++i) {
      const double a = p.a.col(i).norm() / scale;
      if (interior(s, i)) inner = std::max(inner, a);
      if (vertical_depth(s, i) > 2.0 * s.smoothing_length()) lateral = std::max(lateral, a);
    }
    const bool is_uniaxial = shape.isDiagonal();
    std::printf("%s: |sigma| %.3e Pa, spread %.1e of it; |a| interior %.2e, away from top and bottom %.2e of "
                "|sigma|/(rho h)\n",
                is_uniaxial ? "uniaxial" : "general", sigma, spread / sigma, inner, lateral);
    EXPECT_LT(spread, 1e-12 * sigma);
    EXPECT_GT((p.stress[0] - sc.loading.confining * material::Tensor2::Identity()).norm(), 0.05 * sigma);
    EXPECT_LT(inner, 1e-13);
    if (is_uniaxial) {
      EXPECT_LT(lateral, 1e-13);
    } else {
      EXPECT_GT(lateral, 1e-3);  // S·n ≠ 0 on the lateral faces: the test sees their traction
    }
  }
}

// Energy through yield and crushing between bonded platens (docs/model.md §3 "Energy").
// Continuum: σ:ε̇ = Ψ̇ + σ:ε̇ᵖ − ∂Ψ/∂d·ḋ (secant σ = f(d)Cᵉ:εᵉ = ∂Ψ/∂εᵉ), and beyond the confinement
// (σ − σ_c1):ε̇ = d/dt[Ψ − σ_c tr εᵉ] + D_p + D_d − σ_c tr ε̇ᵖ; so W_ext + W_cp = ΔE_kin + W_visc + W_el + D_p
// + D_d, the confinement doing W_cp = ∫σ_c tr ε̇ᵖ on the plastic volume change. W_el comes from the
// state at each output, D_p, D_d, W_cp from each step's material update: no term is a difference of
// the others. Discretely two more terms, computed here from the particles:
// - SPH: Σ_i m_i v_i·a_i + Σ_i V_i(σ_i − σ_c1):L_i cancels pair by pair only for domain pairs at equal
//   density; the rest, unaccounted_pair_power, is the density mismatch and the extrapolated dummy
//   stress doing work on the velocity jump to the platen, (v_j − v_i)·A_j (the dummies' own work of
//   docs/model.md §3): measured 6–9 % of W_ext before crushing on these 20 rows, −1 % after.
// - Volume: Σ_n V^n ΔΨ̂ = V Ψ̂ − Σ_n Ψ̂^{n+1} ΔV (V = m/ρ): a small-strain Ψ̂ per unit current volume misses
//   C = Σ Ψ̂ ΔV, 0.2 % of W_ext before crushing; 1 % once crushing releases the pre-stress energy
//   (Ψ̂ < 0) and the crushed rock compacts under σ_c.
// With both, the balance closes to 0.2 % (measured); the bound is the 1 % of W_ext, from the
// first output on. Inviscid, so that no viscous pair force acts between specimen and moving platen.
TEST(SolverPatch, EnergyBalanceThroughYieldAndCrushing) {
  scene::Scene sc = block("bentheim", 1e-3, 10, 20, -250e6);
  sc.loading.platen_speed = 2.0;
  sc.loading.final_strain = 0.016;
  sc.sph->viscosity_alpha = sc.sph->viscosity_beta = 0.0;
  Solver s(sc);
  const sph::Particles& p = s.particles();
  double pairs = 0.0, volume = 0.0, worst = 0.0, worst_as_issued = 0.0;
  sph::Measures last;
  while (!s.finished()) {
    const StepStart n{p.x, p.v, p.rho};
    s.step();
    pairs += unaccounted_pair_power(s, n) * s.time_step();
    for (int i = 0; i < int(p.domain); ++i)
      volume += stored_energy_density(sc, p.state[i]) * p.mass[i] * (1.0 / p.rho[i] - 1.0 / n.rho[i]);
    if (s.step_count() % 100) continue;
    const sph::Measures m = s.measures();
    const double miss = m.external_work + m.confinement_plastic_work -
                        (m.kinetic_energy + m.viscous_work + m.elastic_energy + m.plastic_dissipation +
                         m.damage_dissipation);
    worst_as_issued = std::max(worst_as_issued, std::abs(miss) / m.external_work);
    worst = std::max(worst, std::abs(miss - pairs + volume) / m.external_work);
    ASSERT_GE(m.plastic_dissipation, last.plastic_dissipation) << "step " << s.step_count();
    ASSERT_GE(m.damage_dissipation, last.damage_dissipation) << "step " << s.step_count();
    last = m;
  }
  std::printf("W_ext %.2f J/m, W_cp %.2f, W_el %.2f, D_p %.2f, D_d %.2f, E_kin %.2f, pairs %.2f, volume %.2f, "
              "max d %.3f\n"
              "balance within %.2e of W_ext with the pair and volume terms, %.2e without\n",
              last.external_work, last.confinement_plastic_work, last.elastic_energy, last.plastic_dissipation,
              last.damage_dissipation, last.kinetic_energy, pairs, volume, last.max_damage, worst, worst_as_issued);
  EXPECT_GT(last.plastic_dissipation, 0.1 * last.external_work);  // through yield
  EXPECT_GT(last.max_damage, 0.5);                                  // and crushing
  EXPECT_LT(worst, 0.01);
}

// The per-step energy sums are part of the continuation: a run resumed from a checkpoint after 300
// steps carries them on to the bit of the uninterrupted run (same threads), through yield.
TEST(SolverPatch, EnergySumsResumeFromACheckpoint) {
  scene::Scene sc = block("bentheim", 1e-3, 10, 20, -250e6);
  sc.loading.platen_speed = 20.0;  // yield within a few hundred steps
  Solver straight(sc), first(sc), resumed(sc);
  for (int k = 0; k < 500; ++k) straight.step();
  for (int k = 0; k < 300; ++k) first.step();
  const auto file = std::filesystem::temp_directory_path() / "crushband_patch_resume_test.h5";
  first.write_checkpoint(file);
  resumed.read_checkpoint(file);
  std::filesystem::remove(file);
  for (int k = 0; k < 200; ++k) resumed.step();
  const sph::Measures a = resumed.measures(), b = straight.measures();
  EXPECT_GT(b.plastic_dissipation, 0.0);
  EXPECT_EQ(a.plastic_dissipation, b.plastic_dissipation);
  EXPECT_EQ(a.damage_dissipation, b.damage_dissipation);
  EXPECT_EQ(a.confinement_plastic_work, b.confinement_plastic_work);
  EXPECT_EQ(a.elastic_energy, b.elastic_energy);
}
