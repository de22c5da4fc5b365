#include "crushband/material/cam_clay.hpp"

#include <cmath>

#include "crushband/material/root_finding.hpp"

namespace crushband::material {

double yield_function(const Parameters& p, const Tensor2& stress, double pc) {  // Eq. 15
  const double pm = mean(stress), q = von_mises(stress);
  return q * q / (p.M * p.M) + pm * (pm - pc);
}

Tensor2 flow_direction(const Parameters& p, const Tensor2& stress, double pc) {  // Eq. 20
  const double pm = mean(stress);
  return (2.0 * pm - pc) / 3.0 * Tensor2::Identity() + 3.0 / (p.M * p.M) * deviator(stress);
}

double plastic_modulus(const Parameters& p, const Tensor2& stress, double pc) {
  const double pm = mean(stress);
  return -hardening_coefficient(p) * pm * pc * (2.0 * pm - pc);
}

double preconsolidation_pressure(const Parameters& p, double pc_n, double plastic_volumetric_increment,
                                 double g_n, double g_new) {  // corrected Eq. 19, integrated
  return pc_n * std::exp(-hardening_coefficient(p) * plastic_volumetric_increment) *
         std::exp((g_new - g_n) / p.lambda_d);
}

namespace {

// Local unknowns (p, p_c) for a given Δφ: p = (p_tr + KΔφ p_c)/(1 + 2KΔφ) from the volumetric
// equation, and p_c = p_c*·exp(−ϑΔφ(2p − p_c)) = p_c*·exp(−cΔφ·(2p_tr − p_c)) with
// c = ϑ/(1 + 2KΔφ). In y = ln(p_c/p_c*) the residual is convex and increasing, so Newton from
// y = 0 converges monotonically after its first step.
struct LocalSolution {
  double p, pc, q;
  bool ok;
};

LocalSolution solve_local(double vartheta, double M, double p_tr, double q_tr, double bulk, double shear,
                          double pc_star, double dphi) {
  const double c = vartheta * dphi / (1.0 + 2.0 * bulk * dphi);
  double y = 0.0;
  bool ok = false;
  for (int it = 0; it < 100; ++it) {
    const double pc = pc_star * std::exp(y);
    const double r = y + c * (2.0 * p_tr - pc);
    const double dr = 1.0 - c * pc;
    const double dy = r / dr;
    y -= dy;
    if (std::abs(dy) <= 1e-15 * (1.0 + std::abs(y))) {
      ok = std::isfinite(y);
      break;
    }
  }
  const double pc = pc_star * std::exp(y);
  const double pm = (p_tr + bulk * dphi * pc) / (1.0 + 2.0 * bulk * dphi);
  const double q = q_tr / (1.0 + 6.0 * shear * dphi / (M * M));
  return {pm, pc, q, ok};
}

}  // namespace

ReturnMappingResult return_mapping(const Parameters& p, const Tensor2& trial_stress, double bulk,
                                   double shear, double pc_star) {
  const double vartheta = hardening_coefficient(p), M2 = p.M * p.M;
  const double p_tr = mean(trial_stress);
  const Tensor2 s_tr = deviator(trial_stress);
  const double s_norm = s_tr.norm(), q_tr = std::sqrt(1.5) * s_norm;

  // Jacobian of (R1, R2, R3) in (p, p_c, Δφ), docs/model.md §2:
  // R1 = p − p_tr + KΔφ(2p − p_c), R2 = p_c − p_c*·exp(−ϑΔφ(2p − p_c)), R3 = q²/M² + p(p − p_c).
  auto jacobian = [&](const LocalSolution& s, double dphi) {
    const double a = 1.0 + 6.0 * shear * dphi / M2;
    const double dq_ddphi = -s.q * (6.0 * shear / M2) / a;
    Eigen::Matrix3d j;
    j << 1.0 + 2.0 * bulk * dphi, -bulk * dphi, bulk * (2.0 * s.p - s.pc),
        2.0 * vartheta * dphi * s.pc, 1.0 - vartheta * dphi * s.pc, vartheta * (2.0 * s.p - s.pc) * s.pc,
        2.0 * s.p - s.pc, -s.p, 2.0 * s.q / M2 * dq_ddphi;
    return j;
  };

  ReturnMappingResult out;
  LocalSolution sol{};
  // Consistency residual F(Δφ) along R1 = R2 = 0, and its total derivative.
  auto consistency = [&](double dphi) {
    sol = solve_local(vartheta, p.M, p_tr, q_tr, bulk, shear, pc_star, dphi);
    const Eigen::Matrix3d j = jacobian(sol, dphi);
    const double f = sol.q * sol.q / M2 + sol.p * (sol.p - sol.pc);
    const Eigen::Vector2d dx = -j.topLeftCorner<2, 2>().partialPivLu().solve(j.topRightCorner<2, 1>());
    const double slope = j(2, 2) + j.bottomLeftCorner<1, 2>().dot(dx);
    return std::pair{f, slope};
  };
  // F(0) > 0 and F → −p_c²/4 < 0 as Δφ → ∞, so a root exists on Δφ > 0.
  const double tolerance = 1e-14 * pc_star * pc_star;  // ~30× the rounding of F
  const RootResult root = find_root(consistency, 0.0, 0.0, INFINITY, tolerance, 200);
  out.iterations = root.iterations;
  // find_root returns the last point it evaluated, so sol is the local solution at root.x.
  out.converged = root.converged && sol.ok;
  if (!out.converged) return out;

  const double dphi = root.x;
  const double a = 1.0 + 6.0 * shear * dphi / M2;
  const Tensor2 n = s_norm > 0.0 ? Tensor2(s_tr / s_norm) : Tensor2::Zero();
  out.multiplier = dphi;
  out.pc = sol.pc;
  out.stress = sol.p * Tensor2::Identity() + s_tr / a;

  // Implicit differentiation: dx = −J⁻¹ ∂R/∂z, z = (p_tr, q_tr, K, μ, p_c*).
  const Eigen::Matrix3d j = jacobian(sol, dphi);
  Eigen::Matrix<double, 3, 5> dr_dz = Eigen::Matrix<double, 3, 5>::Zero();
  dr_dz(0, 0) = -1.0;
  dr_dz(0, 2) = dphi * (2.0 * sol.p - sol.pc);
  dr_dz(1, 4) = -sol.pc / pc_star;
  dr_dz(2, 1) = 2.0 * sol.q / M2 / a;
  dr_dz(2, 3) = 2.0 * sol.q / M2 * (-sol.q * 6.0 * dphi / M2 / a);
  const Eigen::Matrix<double, 3, 5> dx_dz = -j.partialPivLu().solve(dr_dz);
  // q = q_tr/a(Δφ, μ): dq/dz
  Eigen::Matrix<double, 1, 5> dq_dz = -sol.q * 6.0 * shear / M2 / a * dx_dz.row(2);
  dq_dz(1) += 1.0 / a;
  dq_dz(3) += -sol.q * 6.0 * dphi / M2 / a;

  // σ = p·1 + √(2/3)·q·n̂, with dp_tr = (1/3)1:dσ_tr, dq_tr = √(3/2) n̂:dσ_tr,
  // dn̂ = (P_dev − n̂⊗n̂):dσ_tr/‖s_tr‖.
  const Mandel one = identity_mandel(), nm = to_mandel(n);
  const double r23 = std::sqrt(2.0 / 3.0), r32 = std::sqrt(1.5);
  const Mandel dptr = one / 3.0, dqtr = r32 * nm;
  const Mandel dp_dtrial = dx_dz(0, 0) * dptr + dx_dz(0, 1) * dqtr;
  const Mandel dq_dtrial = dq_dz(0) * dptr + dq_dz(1) * dqtr;
  out.dstress_dtrial = one * dp_dtrial.transpose() + r23 * nm * dq_dtrial.transpose() +
                       (deviatoric_projector() - nm * nm.transpose()) / a;
  out.dstress_dbulk = one * dx_dz(0, 2) + r23 * nm * dq_dz(2);
  out.dstress_dshear = one * dx_dz(0, 3) + r23 * nm * dq_dz(3);
  out.dstress_dpc = one * dx_dz(0, 4) + r23 * nm * dq_dz(4);
  return out;
}

}  // namespace crushband::material
