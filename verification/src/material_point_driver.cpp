#include "crushband/verification/material_point_driver.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "crushband/material/bifurcation.hpp"
#include "crushband/material/damage.hpp"
#include "crushband/material/root_finding.hpp"
#include "crushband/io/csv.hpp"
#include "crushband/io/gnuplot.hpp"

namespace crushband::verification {

using material::State;
using material::Tensor2;
using material::Update;

namespace {

// The local model at a point: ε̄ = ε_eq of the driver's strain.
Update local_update(const scene::PointCase& c, const State& s, const Tensor2& strain, bool with_tangent) {
  const auto& p = c.model.parameters;
  const auto& o = c.model.options;
  const double eq = o.damage ? material::local_equivalent_strain(p, o, s, strain) : 0.0;
  return material::update(p, o, s, strain, eq, with_tangent);
}

std::string at_step(const scene::PointCase& c, long step) {
  return c.file.string() + ": step " + std::to_string(step) + " of " + std::to_string(c.path.steps) + ": ";
}

std::string describe(const Update& u) {
  if (u.status == material::UpdateStatus::invalid_input) return "non-finite strain or equivalent strain";
  return "return mapping did not converge (" + std::to_string(u.iterations) + " iterations)";
}

// ε_yy and ε_zz = 0 prescribed; ε_xx such that σ_xx = σ_c, by safeguarded Newton with the
// consistent tangent (including ∂σ/∂ε̄·∂ε_eq/∂ε_xx, since ε̄ is local here).
Update plane_strain_step(const scene::PointCase& c, const State& s, double eps_yy, double guess, long step) {
  const auto& p = c.model.parameters;
  const auto& o = c.model.options;
  Update u;
  auto residual = [&](double eps_xx) {
    Tensor2 e = Tensor2::Zero();
    e(0, 0) = eps_xx;
    e(1, 1) = eps_yy;
    u = local_update(c, s, e, true);
    if (u.status != material::UpdateStatus::ok) return std::pair{std::nan(""), 0.0};
    const double eq_slope = o.damage ? material::equivalent_strain_before_update(p, o, s, e).dstrain(0) : 0.0;
    return std::pair{u.state.stress(0, 0) - c.path.confining, u.tangent(0, 0) + u.dstress_dnonlocal(0) * eq_slope};
  };
  const double tolerance = 1e-9 * std::abs(p.pc0);
  const auto root = material::find_root(residual, guess, -INFINITY, INFINITY, tolerance, 100);
  if (u.status != material::UpdateStatus::ok) throw PathFailure(at_step(c, step) + describe(u));
  if (!root.converged)
    throw PathFailure(at_step(c, step) + "lateral stress Newton did not converge in " +
                      std::to_string(root.iterations) + " iterations (sig_xx - confining = " +
                      std::to_string(u.state.stress(0, 0) - c.path.confining) + " Pa)");
  return u;
}

}  // namespace

State run_point_path(const scene::PointCase& c, bool bifurcation,
                     const std::function<void(const PointRecord&)>& on_record) {
  const auto& p = c.model.parameters;
  const auto& o = c.model.options;
  const auto& path = c.path;
  State s = material::initial_state(p, path.confining);
  auto record = [&](long step) {
    PointRecord r{step, s, 0.0, 0.0};
    if (bifurcation) {
      const auto m = material::bifurcation_minimum(p, o, s);
      r.min_ratio = m.ratio;
      r.min_beta = m.beta;
    }
    on_record(r);
  };
  record(0);
  double eps_xx_prev = 0.0, deps_xx = 0.0;
  for (long step = 1; step <= path.steps; ++step) {
    const double load = path.strain * double(step) / double(path.steps);
    Update u;
    if (path.type == scene::PathType::plane_strain_compression) {
      u = plane_strain_step(c, s, load, eps_xx_prev + deps_xx, step);
      deps_xx = u.state.strain(0, 0) - eps_xx_prev;
      eps_xx_prev = u.state.strain(0, 0);
    } else {
      const Tensor2 e = path.type == scene::PathType::isotropic ? Tensor2(load / 3.0 * Tensor2::Identity())
                                                                 : path.table[step - 1];
      u = local_update(c, s, e, false);
      if (u.status != material::UpdateStatus::ok) throw PathFailure(at_step(c, step) + describe(u));
    }
    s = u.state;
    record(step);
  }
  return s;
}

void write_point_history(const scene::PointCase& c, const std::filesystem::path& out, bool bifurcation) {
  std::vector<std::string> columns{"step",  "eps_xx", "eps_yy", "eps_zz", "eps_xy", "sig_xx",
                                   "sig_yy", "sig_zz", "sig_xy", "p",      "q",      "pc",
                                   "d",      "kappa",  "eps_v_p", "eps_acc_p"};
  if (bifurcation) columns.insert(columns.end(), {"min_det_ratio", "beta_min_deg"});
  io::CsvWriter csv(out, columns);
  std::vector<double> row(columns.size());
  run_point_path(c, bifurcation, [&](const PointRecord& r) {
    const auto& s = r.state;
    row = {double(r.step), s.strain(0, 0), s.strain(1, 1), s.strain(2, 2), s.strain(0, 1),
           s.stress(0, 0), s.stress(1, 1), s.stress(2, 2), s.stress(0, 1), material::mean(s.stress),
           material::von_mises(s.stress), s.pc, s.damage, s.kappa, s.plastic_volumetric_strain,
           s.accumulated_plastic_strain};
    if (bifurcation) row.insert(row.end(), {r.min_ratio, r.min_beta * 180.0 / std::numbers::pi});
    csv.row(row);
  });
}

void plot_point_history(const std::filesystem::path& csv, const std::filesystem::path& png, bool bifurcation) {
  using io::PlotSeries;
  std::vector<io::Panel> panels{
      {"Stress path", "axial strain −ε_{yy} [%]", "stress [MPa]", "",
       {PlotSeries{csv, "eps_yy", "q", "q (von Mises)", -100, 1e-6},
        PlotSeries{csv, "eps_yy", "p", "−p", -100, -1e-6},
        PlotSeries{csv, "eps_yy", "pc", "−p_c", -100, -1e-6}}},
      {"Damage and plastic strain", "axial strain −ε_{yy} [%]", "d", "ε_{acc}^p [%]",
       {PlotSeries{csv, "eps_yy", "d", "d", -100, 1},
        PlotSeries{csv, "eps_yy", "eps_acc_p", "ε_{acc}^p", -100, 100, true}}}};
  if (bifurcation)
    panels.push_back({"Localisation", "axial strain −ε_{yy} [%]", "min det A / det A^e", "band angle β [deg]",
                      {PlotSeries{csv, "eps_yy", "min_det_ratio", "min det A/det A^e", -100, 1},
                       PlotSeries{csv, "eps_yy", "beta_min_deg", "β of the minimum", -100, 1, true}}});
  io::write_figure(png, panels);
}

void write_end_state_bifurcation(const scene::PointCase& c, const std::filesystem::path& out) {
  const State end = run_point_path(c, false, [](const PointRecord&) {});
  io::CsvWriter csv(out, {"beta_deg", "det_ratio"});
  for (const auto& sample : material::bifurcation_scan(c.model.parameters, c.model.options, end, 361))
    csv.row({sample.beta * 180.0 / std::numbers::pi, sample.ratio});
}

}  // namespace crushband::verification
