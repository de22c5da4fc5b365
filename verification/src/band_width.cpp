#include "crushband/verification/band_width.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "crushband/io/csv.hpp"
#include "crushband/scene/scene.hpp"
#include "crushband/sph/kernel.hpp"

namespace crushband::verification {

GaussianFit fit_gaussian(std::span<const double> s, std::span<const double> f, bool baseline) {
  if (s.size() != f.size() || s.size() < 5) throw std::invalid_argument("fit_gaussian: need ≥ 5 samples");
  const std::size_t n = s.size();
  const std::size_t peak = std::size_t(std::max_element(f.begin(), f.end()) - f.begin());
  const double floor = baseline ? *std::min_element(f.begin(), f.end()) : 0.0;
  if (!(f[peak] - floor > 0.0)) return {};
  std::size_t above = 0;
  for (double v : f) above += v - floor > 0.5 * (f[peak] - floor);
  const Eigen::Index m = baseline ? 4 : 3;  // a, s0, σ (, c)
  Eigen::VectorXd p(m);
  p.head(3) << f[peak] - floor, s[peak], std::max(double(above) * std::abs(s[1] - s[0]) / 2.3548, 1e-12);
  if (baseline) p(3) = floor;
  auto residual = [&](const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    r.resize(Eigen::Index(n));
    if (J) J->resize(Eigen::Index(n), m);
    for (std::size_t k = 0; k < n; ++k) {
      const double z = (s[k] - q(1)) / q(2), g = std::exp(-0.5 * z * z);
      r(Eigen::Index(k)) = q(0) * g + (baseline ? q(3) : 0.0) - f[k];
      if (!J) continue;
      J->row(Eigen::Index(k)).head(3) << g, q(0) * g * z / q(2), q(0) * g * z * z / q(2);
      if (baseline) (*J)(Eigen::Index(k), 3) = 1.0;
    }
  };
  Eigen::VectorXd r, trial_r;
  Eigen::MatrixXd J;
  residual(p, r, &J);
  double lambda = 1e-3;
  for (int it = 0; it < 200; ++it) {
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    const Eigen::MatrixXd damped = A + lambda * Eigen::MatrixXd(A.diagonal().asDiagonal());
    const Eigen::VectorXd dp = -damped.ldlt().solve(g);
    Eigen::VectorXd trial = p + dp;
    trial(2) = std::abs(trial(2));
    residual(trial, trial_r, nullptr);
    if (trial_r.squaredNorm() < r.squaredNorm()) {
      p = trial;
      residual(p, r, &J);
      lambda = std::max(lambda / 3.0, 1e-12);
      if (dp.norm() < 1e-12 * p.norm()) break;
    } else {
      lambda *= 4.0;
    }
  }
  GaussianFit fit;
  fit.amplitude = p(0);
  fit.centre = p(1);
  fit.sigma = std::abs(p(2));
  fit.fwhm = 2.0 * std::sqrt(2.0 * std::log(2.0)) * fit.sigma;
  fit.baseline = baseline ? p(3) : 0.0;
  fit.rms_misfit = std::sqrt(r.squaredNorm() / double(n)) / std::abs(fit.amplitude);
  // A "band" wider than the sampled line is a flat profile (the whole section crushed), not a band.
  const bool wider_than_line = fit.fwhm >= std::abs(s.back() - s.front());
  fit.flat = wider_than_line && fit.amplitude > 0.0;
  fit.found = !wider_than_line && fit.amplitude > 0.0;
  return fit;
}

std::vector<double> sample_vertical_line(std::span<const double> x, std::span<const double> y,
                                         std::span<const double> value, double h, double x0,
                                         std::span<const double> s) {
  const sph::WendlandC2<2> w(h);
  std::vector<double> out(s.size(), 0.0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    double sum = 0.0, weight = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double wi = w.value(std::hypot(x[i] - x0, y[i] - s[k]));
      sum += wi * value[i];
      weight += wi;
    }
    out[k] = weight > 0.0 ? sum / weight : 0.0;
  }
  return out;
}

std::vector<double> sample_cells_on_vertical_line(std::span<const double> x, std::span<const double> y,
                                                  std::span<const double> value, double x0, std::span<const double> s) {
  std::vector<double> out(s.size(), 0.0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    double best = INFINITY;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (const double d = std::hypot(x[i] - x0, y[i] - s[k]); d < best) best = d, out[k] = value[i];
  }
  return out;
}

namespace {

std::vector<double> line_points(double spacing, double height) {
  std::vector<double> s;
  for (double y = 0.0; y <= height; y += 0.25 * spacing) s.push_back(y);
  return s;
}

BandSection section(double x0, std::span<const double> s, const std::vector<double>& f) {
  return {x0, fit_gaussian(s, f), fit_gaussian(s, f, true)};
}

}  // namespace

std::vector<BandSection> band_widths_of_particles(std::span<const double> x, std::span<const double> y,
                                                  std::span<const double> plastic_strain, double h,
                                                  double spacing, double height, std::span<const double> xs) {
  const std::vector<double> s = line_points(spacing, height);
  std::vector<BandSection> out;
  for (double x0 : xs) out.push_back(section(x0, s, sample_vertical_line(x, y, plastic_strain, h, x0, s)));
  return out;
}

EndField end_field_of_run(const std::filesystem::path& run_dir) {
  const scene::Scene sc = scene::load_scene(run_dir / "scene.toml");
  EndField f;
  f.fem = std::filesystem::exists(run_dir / "final_cells.csv");
  if (!f.fem && !std::filesystem::exists(run_dir / "final_particles.csv"))
    throw std::runtime_error(run_dir.string() + ": neither final_particles.csv (SPH) nor final_cells.csv (FEM): " +
                             "the run has not finished, or this is not a run folder");
  if (f.fem ? !sc.fem : !sc.sph) throw std::runtime_error((run_dir / "scene.toml").string() + ": no section for this run");
  auto data = io::read_csv(run_dir / (f.fem ? "final_cells.csv" : "final_particles.csv"));
  f.x = std::move(data.at("x")), f.y = std::move(data.at("y"));
  f.damage = std::move(data.at("damage")), f.plastic_strain = std::move(data.at("eps_acc_p"));
  f.spacing = f.fem ? sc.fem->element_size : sc.sph->spacing;
  f.height = sc.geometry.height;
  f.kernel_radius = f.fem ? 0.0 : sc.sph->kh * sc.sph->spacing;
  return f;
}

std::vector<BandSection> band_widths_of_run(const std::filesystem::path& run_dir, std::span<const double> xs) {
  const EndField f = end_field_of_run(run_dir);
  if (!f.fem) return band_widths_of_particles(f.x, f.y, f.plastic_strain, f.kernel_radius, f.spacing, f.height, xs);
  const std::vector<double> s = line_points(f.spacing, f.height);
  std::vector<BandSection> out;
  for (double x0 : xs) out.push_back(section(x0, s, sample_cells_on_vertical_line(f.x, f.y, f.plastic_strain, x0, s)));
  return out;
}

}  // namespace crushband::verification
