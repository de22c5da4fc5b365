// Modified Cam-Clay return mapping (docs/model.md §2): elastic region, consistency, closed-form
// isotropic compression, an independent rate integration, and first-order step convergence.
#include <gtest/gtest.h>

#include <boost/math/special_functions/lambert_w.hpp>
#include <cmath>
#include <random>

#include "crushband/material/cam_clay.hpp"
#include "crushband/material/damage.hpp"
#include "test_support.hpp"

using namespace crushband::material;
using namespace crushband::material::testing;

TEST(CamClay, ElasticInsideTheSurface) {
  const Parameters p = preset_or_die("bentheim");
  const State s0 = initial_state(p, -250e6);
  const Tensor2 e = diag(2e-4, -6e-4, 0.0);
  const Update u = local_step(p, mcc_only(), s0, e);
  ASSERT_EQ(u.status, UpdateStatus::ok);
  EXPECT_FALSE(u.state.plastic);
  const Tensor2 expected = s0.stress + from_mandel(isotropic_elasticity(bulk_modulus(p), shear_modulus(p)) * to_mandel(e));
  EXPECT_LT((u.state.stress - expected).norm(), 1e-12 * expected.norm());
  EXPECT_EQ(u.state.pc, p.pc0);
  EXPECT_EQ(u.state.accumulated_plastic_strain, 0.0);
}

TEST(CamClay, EveryPlasticReturnLandsOnTheSurface) {
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const char* name : {"bentheim", "berea", "tuffeau"}) {
    const Parameters p = preset_or_die(name);
    for (double confining : {0.1 * p.pc0, 0.5 * p.pc0, 0.9 * p.pc0}) {
      int plastic = 0;
      for (int trial = 0; trial < 200; ++trial) {
        Mandel m;
        for (int a = 0; a < 6; ++a) m(a) = u(rng);
        const Tensor2 de = 0.02 * std::abs(u(rng)) * from_mandel(m);
        const Update r = local_step(p, mcc_only(), initial_state(p, confining), de);
        ASSERT_EQ(r.status, UpdateStatus::ok);
        if (!r.state.plastic) continue;
        ++plastic;
        // Newton stops at |F| ≤ 1e-14·p_c*²; allow rounding of the final stress assembly.
        EXPECT_LE(std::abs(yield_function(p, r.state.stress, r.state.pc)), 1e-12 * r.state.pc * r.state.pc)
            << name;
        EXPECT_GE(r.state.accumulated_plastic_strain, 0.0);
      }
      EXPECT_GT(plastic, 20) << name << ": too few plastic samples to test";
    }
  }
}

// Isotropic compression on the cap with constant K: p = p_c, ṗ = K(ε̇_v − ε̇_v^p),
// ṗ_c = −ϑ ε̇_v^p p_c give ln x + c(x − 1) = −ϑ(ε_v − ε_v,y), x = p/p_y, c = ϑ|p_y|/K, so
// x = W(c·e^(c − ϑΔε_v))/c. The exponential p_c update reproduces it at any step size.
double isotropic_cap_pressure(const Parameters& p, double confining, double eps_v) {
  const double K = bulk_modulus(p), vartheta = hardening_coefficient(p);
  const double eps_yield = (p.pc0 - confining) / K;
  if (eps_v >= eps_yield) return confining + K * eps_v;
  const double c = vartheta * std::abs(p.pc0) / K;
  const double delta = eps_v - eps_yield;  // < 0
  const double x = boost::math::lambert_w0(c * std::exp(c - vartheta * delta)) / c;
  return x * p.pc0;
}

TEST(CamClay, IsotropicCompressionMatchesLambertWClosedForm) {
  for (const char* name : {"bentheim", "tuffeau"}) {
    const Parameters p = preset_or_die(name);
    const double confining = 0.6 * p.pc0, final_strain = -0.06;
    for (int steps : {1, 3, 17, 200}) {
      State s = initial_state(p, confining);
      double worst = 0.0;
      for (int i = 1; i <= steps; ++i) {
        const double ev = final_strain * i / steps;
        const Update u = local_step(p, mcc_only(), s, ev / 3.0 * Tensor2::Identity());
        ASSERT_EQ(u.status, UpdateStatus::ok);
        s = u.state;
        const double exact = isotropic_cap_pressure(p, confining, ev);
        worst = std::max(worst, std::abs(mean(s.stress) - exact) / std::abs(exact));
      }
      EXPECT_LT(worst, 1e-11) << name << " with " << steps << " steps";
      EXPECT_LT(s.plastic_volumetric_strain, 0.0);
      EXPECT_NEAR(s.pc, mean(s.stress), 1e-11 * std::abs(s.pc));
    }
  }
}

namespace {
// Independent reference: the rate equations dσ = Cᵉᵖ:dε, dp_c = −ϑ φ̇ (2p − p_c) p_c with
// Cᵉᵖ = Cᵉ − (Cᵉ:n)⊗(n:Cᵉ)/(n:Cᵉ:n + H), integrated by RK4 in many sub-steps from the exact
// yield point of a proportional strain path ε(t) = t·Δ.
struct RateState {
  Eigen::Matrix<double, 6, 1> sigma;
  double pc;
};

RateState rate(const Parameters& p, const RateState& y, const Eigen::Matrix<double, 6, 1>& de) {
  const double K = bulk_modulus(p), mu = shear_modulus(p), M2 = p.M * p.M;
  const double vt = (1 + p.void_ratio) / (p.lambda - p.kappa_swelling);
  Eigen::Matrix<double, 6, 6> ce = Eigen::Matrix<double, 6, 6>::Zero();  // Voigt-free Mandel, written out
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) ce(i, j) = K - 2.0 * mu / 3.0 + (i == j ? 2.0 * mu : 0.0);
  for (int i = 3; i < 6; ++i) ce(i, i) = 2.0 * mu;
  const double pm = (y.sigma(0) + y.sigma(1) + y.sigma(2)) / 3.0;
  Eigen::Matrix<double, 6, 1> s = y.sigma;
  for (int i = 0; i < 3; ++i) s(i) -= pm;
  Eigen::Matrix<double, 6, 1> n = 3.0 / M2 * s;
  for (int i = 0; i < 3; ++i) n(i) += (2 * pm - y.pc) / 3.0;
  const double H = -vt * pm * y.pc * (2 * pm - y.pc);
  const double phidot = n.dot(ce * de) / (n.dot(ce * n) + H);
  return {ce * de - phidot * (ce * n), -vt * phidot * (2 * pm - y.pc) * y.pc};
}

RateState reference_path(const Parameters& p, double confining, const Tensor2& total) {
  const Mandel d = to_mandel(total);
  const Tangent ce = isotropic_elasticity(bulk_modulus(p), shear_modulus(p));
  const Mandel s0 = to_mandel(confining * Tensor2::Identity()), ds = ce * d;
  // F(σ0 + t·dσ) = 0 is quadratic in t: yield at its root in (0, 1].
  auto F = [&](double t) { return yield_function(p, from_mandel(s0 + t * ds), p.pc0); };
  const double f0 = F(0), f1 = F(1), fh = F(0.5);
  const double a = 2 * (f1 - 2 * fh + f0), b = f1 - f0 - a, c = f0;  // F = a t² + b t + c
  const double ty = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
  RateState y{s0 + ty * ds, p.pc0};
  const int n = 20000;
  const Mandel h = (1.0 - ty) / n * d;
  for (int i = 0; i < n; ++i) {
    const RateState k1 = rate(p, y, h);
    const RateState k2 = rate(p, {y.sigma + 0.5 * k1.sigma, y.pc + 0.5 * k1.pc}, h);
    const RateState k3 = rate(p, {y.sigma + 0.5 * k2.sigma, y.pc + 0.5 * k2.pc}, h);
    const RateState k4 = rate(p, {y.sigma + k3.sigma, y.pc + k3.pc}, h);
    y.sigma += (k1.sigma + 2 * k2.sigma + 2 * k3.sigma + k4.sigma) / 6.0;
    y.pc += (k1.pc + 2 * k2.pc + 2 * k3.pc + k4.pc) / 6.0;
  }
  return y;
}

double return_mapping_error(const Parameters& p, double confining, const Tensor2& total, int steps,
                            const RateState& ref) {
  State s = initial_state(p, confining);
  for (int i = 1; i <= steps; ++i) {
    const Update u = local_step(p, mcc_only(), s, total * double(i) / steps);
    EXPECT_EQ(u.status, UpdateStatus::ok);
    s = u.state;
  }
  return (to_mandel(s.stress) - ref.sigma).norm() / ref.sigma.norm();
}
}  // namespace

TEST(CamClay, PlaneStrainMatchesRateIntegrationWithFirstOrderConvergence) {
  const Parameters p = preset_or_die("tuffeau");
  const double confining = -4e6;
  // Plane strain (ε_zz = 0), axial shortening with lateral expansion: onto the cap and along it.
  const Tensor2 total = diag(0.006, -0.02, 0.0);
  const RateState ref = reference_path(p, confining, total);
  ASSERT_LT(yield_function(p, from_mandel(ref.sigma), ref.pc), 1e-8 * ref.pc * ref.pc);
  std::vector<double> errors;
  for (int steps : {25, 50, 100, 200, 400}) errors.push_back(return_mapping_error(p, confining, total, steps, ref));
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    std::printf("steps %d: error %.3e, observed order %.3f\n", 25 << i, errors[i], order);
    // Backward Euler is first order; the yield kink inside a step adds a first-order term too.
    EXPECT_GT(order, 0.8);
    EXPECT_LT(order, 1.3);
  }
  EXPECT_LT(errors.back(), 2e-3);
}
