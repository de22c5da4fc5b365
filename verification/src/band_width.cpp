#include "crushband/verification/band_width.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "crushband/scene/csv.hpp"
#include "crushband/scene/scene.hpp"
#include "crushband/sph/kernel.hpp"

namespace crushband::verification {

GaussianFit fit_gaussian(std::span<const double> s, std::span<const double> f) {
  if (s.size() != f.size() || s.size() < 4) throw std::invalid_argument("fit_gaussian: need ≥ 4 samples");
  const std::size_t n = s.size();
  const std::size_t peak = std::size_t(std::max_element(f.begin(), f.end()) - f.begin());
  if (!(f[peak] > 0.0)) return {};
  std::size_t above = 0;
  for (double v : f) above += v > 0.5 * f[peak];
  Eigen::Vector3d p(f[peak], s[peak], std::max(double(above) * std::abs(s[1] - s[0]) / 2.3548, 1e-12));
  auto residual = [&](const Eigen::Vector3d& q, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    r.resize(Eigen::Index(n));
    if (J) J->resize(Eigen::Index(n), 3);
    for (std::size_t k = 0; k < n; ++k) {
      const double z = (s[k] - q(1)) / q(2), g = std::exp(-0.5 * z * z);
      r(Eigen::Index(k)) = q(0) * g - f[k];
      if (J) (*J).row(Eigen::Index(k)) << g, q(0) * g * z / q(2), q(0) * g * z * z / q(2);
    }
  };
  Eigen::VectorXd r, trial_r;
  Eigen::MatrixXd J;
  residual(p, r, &J);
  double lambda = 1e-3;
  for (int it = 0; it < 200; ++it) {
    const Eigen::Matrix3d A = J.transpose() * J;
    const Eigen::Vector3d g = J.transpose() * r;
    const Eigen::Vector3d dp = -(A + lambda * Eigen::Matrix3d(A.diagonal().asDiagonal())).ldlt().solve(g);
    Eigen::Vector3d trial = p + dp;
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
  GaussianFit fit{p(0), p(1), std::abs(p(2)), 2.0 * std::sqrt(2.0 * std::log(2.0)) * std::abs(p(2)), 0.0, true};
  fit.rms_misfit = std::sqrt(r.squaredNorm() / double(n)) / std::abs(fit.amplitude);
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

std::vector<BandSection> band_widths_of_run(const std::filesystem::path& run_dir, std::span<const double> xs) {
  const scene::Scene sc = scene::load_scene(run_dir / "scene.toml");
  const bool fem = std::filesystem::exists(run_dir / "final_cells.csv");
  if (fem ? !sc.fem : !sc.sph) throw std::runtime_error((run_dir / "scene.toml").string() + ": no section for this run");
  const auto data = scene::read_csv(run_dir / (fem ? "final_cells.csv" : "final_particles.csv"));
  const double spacing = fem ? sc.fem->element_size : sc.sph->spacing;
  std::vector<double> s;
  for (double y = 0.0; y <= sc.geometry.height; y += 0.25 * spacing) s.push_back(y);
  std::vector<BandSection> out;
  for (double x0 : xs) {
    const auto f = fem ? sample_cells_on_vertical_line(data.at("x"), data.at("y"), data.at("eps_acc_p"), x0, s)
                       : sample_vertical_line(data.at("x"), data.at("y"), data.at("eps_acc_p"), sc.sph->kh * spacing,
                                              x0, s);
    out.push_back({x0, fit_gaussian(s, f)});
  }
  return out;
}

}  // namespace crushband::verification
