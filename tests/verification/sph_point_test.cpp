// The SPH against the material point of `crushband point` (docs/model.md §2–3): an unnotched Tuffeau
// block at σ_c = −4 MPa between frictionless platens, confined on its free sides, with the default
// integral damage, is compressed in plane strain through yield (γ_a ≈ 0.43 %) and into damage (the
// point's onset at γ_a ≈ 0.80 %). The point is driven on the same path: σ_xx = σ_c, ε_zz = 0,
// prescribed ε_yy, with the local ε̄ (which the nonlocal average of a homogeneous field equals).
//
// Measured (kernel correction on): the SPH platen stress q_d is first-order low, up to 13 %/6.7 % in
// the elastic range and 7.1 %/3.7 % after yield at 10×20/20×40 particles, and p_c (particle mean)
// 1.0 %/0.5 % less hardened. Two boundary layers of a few particles cause it: the platen rows see
// rigid dummies, so the particles' mean ε_yy is only 0.94 (0.97) of ln(1 − γ_a), and the truncated
// kernel at the free sides transmits 5.5 % less force through the platen than W·(σ_yy − σ_c) at
// 10×20, while the particles' stress is uniform and follows the point at their mean strain to
// 0.03 %. Neither resolution meets 2 %; the Richardson extrapolation 2·e(20×40) − e(10×20) of the
// error does: ≤ 1.7 % in the elastic range (residual start-up ringing), ≤ 0.4 % after yield.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "crushband/material/presets.hpp"
#include "crushband/sph/solver.hpp"
#include "crushband/verification/material_point_driver.hpp"

using namespace crushband;

namespace {

constexpr double confining = -4e6;
constexpr double final_strain = 0.0092;  // γ_a: past the peak at both resolutions
constexpr double row_interval = 1e-4;    // γ_a between compared rows
constexpr double yield_window = 0.0078;  // the last compared γ_a, before the point's damage onset
constexpr long point_steps = 4600;       // 2e-6 of ε_yy per step

// nx × 2nx particles at Δ = 1 mm. The platen moves at 1e-3 c_s and the particles start with the
// homogeneous elastic velocity field of that motion, so only the boundary layers ring at the start.
// C0 = 0.25 instead of 0.1: measured, it moves the platen stress by < 0.2 % on this path.
scene::Scene homogeneous_block(long nx) {
  scene::Scene s;
  s.file = "sph_point.toml";
  s.name = "sph_point";
  s.text = "sph against point, tuffeau";
  s.geometry = {double(nx) * 1e-3, double(2 * nx) * 1e-3, std::nullopt};
  s.model.preset = "tuffeau";
  s.model.parameters = *material::preset("tuffeau");
  const double c = std::sqrt(s.model.parameters.E / s.model.parameters.rho0);
  s.loading = {confining, 1e-3 * c, final_strain, scene::PlatenContact::frictionless};
  scene::SphSettings sph;
  sph.spacing = 1e-3;
  sph.boundary_layers = 3;
  sph.courant = 0.25;
  sph.output_interval = row_interval;
  sph.kernel_correction = true;  // without it the edge columns lag: 8.5 % low after yield at 10×20
  s.sph = sph;
  return s;
}

struct Row {
  double strain = 0, differential = 0, balance = 0, pc = 0, mean_damage = 0, max_damage = 0, quasi_static = 0;
  double particle_strain = 0, particle_differential = 0;  // means of ε_yy and σ_c − σ_yy over the particles
};

struct SphRun {
  std::vector<Row> rows;  // the first step past each multiple of row_interval
  Row peak;               // the step of the largest q_d
};

Row row_of(const sph::Solver& s) {
  const sph::Measures m = s.measures();
  const sph::Particles& p = s.particles();
  // Top and bottom platen forces apart, as a fraction of the differential force W·q_d.
  const double balance = (m.bottom_force - m.axial_force) / (m.differential_stress * s.specimen().width);
  Row r{m.axial_strain, m.differential_stress, balance, 0, 0, m.max_damage, m.quasi_static};
  for (int i = 0; i < int(p.domain); ++i) {
    r.pc += p.state[i].pc / double(p.domain);
    r.mean_damage += p.state[i].damage / double(p.domain);
    r.particle_strain += p.state[i].strain(1, 1) / double(p.domain);
    r.particle_differential += (confining - p.stress[i](1, 1)) / double(p.domain);
  }
  return r;
}

SphRun run_sph(long nx) {
  const scene::Scene sc = homogeneous_block(nx);
  sph::Solver s(sc);
  const double rate = -sc.loading.platen_speed / s.specimen().height, nu = sc.model.parameters.nu;
  const sph::Particles& p = s.particles();
  for (int i = 0; i < int(p.domain); ++i)  // ε̇_xx = −ν/(1 − ν)·ε̇_yy keeps σ_xx = σ_c
    s.velocities().col(i) = Eigen::Vector2d(-nu / (1 - nu) * rate * p.x(0, i), rate * p.x(1, i));
  SphRun run;
  while (!s.finished()) {
    s.step();
    const double differential = s.measures().differential_stress;
    if (differential > run.peak.differential) run.peak = row_of(s);
    if (s.measures().axial_strain >= double(run.rows.size() + 1) * row_interval) run.rows.push_back(row_of(s));
  }
  return run;
}

// The point's q_d, as a force per initial width (× exp ε_xx, the lateral stretch) for the platen
// and as the stress for the particles, and its p_c and d.
struct PointValues {
  double differential, stress, pc, damage;
};

PointValues point_values(const material::State& s) {
  const double q = confining - s.stress(1, 1);
  return {q * std::exp(s.strain(0, 0)), q, s.pc, s.damage};
}

// The SPH strain is the integral of sym(L)Δt, the logarithmic strain: γ_a maps to ε_yy = ln(1 − γ_a).
double point_strain(double axial_strain) { return std::log(1.0 - axial_strain); }

class SphAgainstPoint : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    coarse = run_sph(10);
    fine = run_sph(20);
    scene::PointCase c;
    c.file = "sph_point";
    c.model = homogeneous_block(10).model;
    c.model.damage.model = scene::NonlocalModel::local;  // the nonlocal ε̄ of a homogeneous field
    c.path = {scene::PathType::plane_strain_compression, point_strain(final_strain), point_steps, confining, {}};
    verification::run_point_path(c, false, [](const verification::PointRecord& r) { point.push_back(r.state); });
  }

  static PointValues point_at(double axial_strain) { return point_at_strain(point_strain(axial_strain)); }
  // Linear in ε_yy between the point's steps.
  static PointValues point_at_strain(double eps_yy) {
    const double x = eps_yy / point_strain(final_strain) * double(point_steps);
    const long k = std::clamp(long(x), 0L, point_steps - 1);
    const double w = x - double(k);
    const PointValues a = point_values(point[std::size_t(k)]), b = point_values(point[std::size_t(k + 1)]);
    auto mix = [&](double PointValues::*v) { return (1 - w) * a.*v + w * b.*v; };
    return {mix(&PointValues::differential), mix(&PointValues::stress), mix(&PointValues::pc),
            mix(&PointValues::damage)};
  }

  static inline SphRun coarse, fine;
  static inline std::vector<material::State> point;
};

}  // namespace

// Rows every 0.01 % of γ_a from 0.15 % to 0.78 %: before 0.15 % the start-up transient still rings
// (the imposed velocity field is the interior's, not that of the platen layers; measured up to 2.7 %
// at 0.12 %, ≤ 1.5 % after 0.14 %). The bound is the 2 % of the current q_d, on the Richardson
// extrapolation of the first-order error (the boundary layers above); the order itself must be
// 1 ± 0.3 (measured 0.93). p_c: 2 % of the point's hardening p_c − p_c0 at the end of the window (at
// yield the current hardening is 0), except within 0.05 % of γ_a after the point's yield, where the
// yield of the SPH runs lags by their compliance (0.03 % at 10×20) and the error is not smooth in Δ.
// d: the plastic driver starts damage only once ε_eq(εᵖ) reaches κ0, which the point does at
// 0.80 %: d = 0 exactly. And without the boundary layers, at each resolution: the particles' mean
// σ_c − σ_yy against the point at their mean ε_yy within 0.5 % (the same law on the same strain;
// what remains is the non-uniformity near the boundary layers, measured 0.03 %).
TEST_F(SphAgainstPoint, ThroughYieldThePlatenStressAndPcConvergeToThePoint) {
  const material::Parameters p = *material::preset("tuffeau");
  const double hardening = std::abs(point_at(yield_window).pc - p.pc0);
  ASSERT_GT(hardening, 0.05 * std::abs(p.pc0));  // it yielded and hardened
  double worst_coarse = 0, worst_fine = 0, worst_q = 0, worst_pc = 0, worst_balance = 0, order = 0;
  double worst_particles = 0;
  const auto first_plastic =
      std::find_if(point.begin(), point.end(), [](const material::State& s) { return s.plastic; });
  const double yield = 1.0 - std::exp(first_plastic->strain(1, 1));
  std::size_t k = 14;
  for (; k < coarse.rows.size() && coarse.rows[k].strain <= yield_window; ++k) {
    const Row &c = coarse.rows[k], &f = fine.rows[k];
    const double ec = c.differential / point_at(c.strain).differential - 1.0;
    const double ef = f.differential / point_at(f.strain).differential - 1.0;
    const double pc_extrapolated = 2 * (f.pc - point_at(f.strain).pc) - (c.pc - point_at(c.strain).pc);
    EXPECT_LT(std::abs(2 * ef - ec), 0.02) << "q_d at gamma_a " << c.strain;
    const bool just_past_yield = c.strain >= yield && c.strain <= yield + 5e-4;
    if (!just_past_yield) {
      EXPECT_LT(std::abs(pc_extrapolated), 0.02 * hardening) << "p_c at gamma_a " << c.strain;
      worst_pc = std::max(worst_pc, std::abs(pc_extrapolated) / hardening);
    }
    EXPECT_EQ(c.max_damage, 0.0) << c.strain;
    EXPECT_EQ(f.max_damage, 0.0) << f.strain;
    for (const Row* r : {&c, &f}) {
      const double e = r->particle_differential / point_at_strain(r->particle_strain).stress - 1.0;
      EXPECT_LT(std::abs(e), 0.005) << "particle stress at gamma_a " << r->strain;
      worst_particles = std::max(worst_particles, std::abs(e));
    }
    worst_coarse = std::max(worst_coarse, std::abs(ec));
    worst_fine = std::max(worst_fine, std::abs(ef));
    worst_q = std::max(worst_q, std::abs(2 * ef - ec));
    worst_balance = std::max({worst_balance, std::abs(c.balance), std::abs(f.balance)});
    order = std::log2(ec / ef);
  }
  const Row &c = coarse.rows[k - 1], &f = fine.rows[k - 1];
  std::printf("q_d vs point: worst |error| %.2f %% (10x20), %.2f %% (20x40), Richardson %.2f %%, "
              "order at the end %.2f\n"
              "p_c: worst Richardson error %.2f %% of the hardening %.3f MPa; top/bottom platen force %.2e apart; "
              "Ekin/Wext at the end %.2e (10x20), %.2e (20x40)\n"
              "particle-mean sigma_c - sigma_yy vs point at the particle-mean eps_yy (%.4f, %.4f of ln(1 - gamma_a)): "
              "worst %.3f %%\n",
              100 * worst_coarse, 100 * worst_fine, 100 * worst_q, order, 100 * worst_pc, hardening / 1e6,
              worst_balance, c.quasi_static, f.quasi_static, c.particle_strain / point_strain(c.strain),
              f.particle_strain / point_strain(f.strain), 100 * worst_particles);
  EXPECT_NEAR(order, 1.0, 0.3);
  // Quasi-static: the platens carry the same force, and E_kin/W_ext is that of the imposed steady
  // motion, ρv_p²/6 = 170 J/m³ over W_ext/(WH) ≈ 2.5e4 J/m³ at 0.78 % (7e-3), not of waves.
  EXPECT_LT(worst_balance, 0.01);
  EXPECT_LT(std::max(c.quasi_static, f.quasi_static), 0.01);
}

// Damage onset. The point's q_d peaks where d starts (γ_a ≈ 0.80 %) and then drops by a third within
// 0.05 % of γ_a: d'(κ0) = 1/κ0 + ab ≈ 5400, and det A/det Aᵉ < 0 from the first damaged step
// (`crushband point --bifurcation`), so no homogeneous damaged state exists to compare d on: the
// SPH field is already non-uniform at its first damaged row (spread of d over particles ≥ mean d,
// damage begins at the free sides). Compared instead: the peak q_d and the γ_a at the peak, as the
// Richardson extrapolation (first order, as above) within 2 %; and that the peak is the onset of
// damage, not a plastic limit: mean d < 0.05 at the SPH peak (measured 0.009, 0.011: the free sides
// start first), > 0.1 at 0.05 % of γ_a after it (the point's d rises by 0.2 in that span).
TEST_F(SphAgainstPoint, PeakStressAndItsStrainConvergeToThePointAtDamageOnset) {
  std::size_t top = 0;
  for (std::size_t k = 0; k < point.size(); ++k)
    if (point_values(point[k]).differential > point_values(point[top]).differential) top = k;
  const double peak = point_values(point[top]).differential;
  const double at_peak = 1.0 - std::exp(point[top].strain(1, 1));
  ASSERT_EQ(point[top].damage, 0.0);
  ASSERT_GT(point[top + 1].damage, 0.0);  // the point's peak is its damage onset
  const double q_extrapolated = 2 * fine.peak.differential - coarse.peak.differential;
  const double strain_extrapolated = 2 * fine.peak.strain - coarse.peak.strain;
  std::printf("peak q_d %.4f MPa at gamma_a %.5f (point); %.4f at %.5f (10x20), %.4f at %.5f (20x40); "
              "Richardson %.4f at %.5f\n",
              peak / 1e6, at_peak, coarse.peak.differential / 1e6, coarse.peak.strain, fine.peak.differential / 1e6,
              fine.peak.strain, q_extrapolated / 1e6, strain_extrapolated);
  EXPECT_NEAR(q_extrapolated / peak, 1.0, 0.02);
  EXPECT_NEAR(strain_extrapolated / at_peak, 1.0, 0.02);
  for (const SphRun* run : {&coarse, &fine}) {
    EXPECT_LT(run->peak.mean_damage, 0.05);
    const auto after = std::find_if(run->rows.begin(), run->rows.end(),
                                    [&](const Row& r) { return r.strain >= run->peak.strain + 5e-4; });
    ASSERT_NE(after, run->rows.end());
    std::printf("  at the peak mean d %.4f, max d %.4f; %.5f past the peak: mean d %.3f (point %.3f), "
                "max d - mean %.3f\n",
                run->peak.mean_damage, run->peak.max_damage, after->strain - run->peak.strain, after->mean_damage,
                point_at(after->strain).damage, after->max_damage - after->mean_damage);
    EXPECT_GT(after->mean_damage, 0.1);
  }
}
