// The analytic suites: kernel moments, Morris Laplacian convergence, the numerical extremes and
// the band-width fit on synthetic profiles. Each writes CSV + PNG and returns its findings.
#include "crushband/verification/suites.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <sstream>

#include "crushband/io/csv.hpp"
#include "crushband/io/gnuplot.hpp"
#include "crushband/scene/scene.hpp"
#include "crushband/verification/band_width.hpp"
#include "crushband/verification/kernel_moments.hpp"
#include "crushband/verification/laplacian.hpp"
#include "crushband/verification/stability.hpp"
#include "crushband/verification/studies.hpp"
#include "crushband/verification/study_jobs.hpp"
#include "crushband/verification/suite_text.hpp"

namespace crushband::verification {

namespace fs = std::filesystem;

const std::vector<std::string>& suite_names() {
  static const std::vector<std::string> names = {"kernel",       "laplacian", "stability", "bandwidth", "compare",
                                                 "resolution",   "length_scale", "readings", "tradeoff",
                                                 "paper"};
  return names;
}

void require_suite(const std::string& name) {
  const auto& names = suite_names();
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw scene::InputError("verify: unknown suite '" + name + "' (one of " + list + ")");
}

namespace {
// How many of the runs the cache does not hold finished.
std::size_t unfinished(const std::vector<StudyRun>& runs) {
  return std::size_t(std::count_if(runs.begin(), runs.end(), [](const StudyRun& r) { return !run_command(r).empty(); }));
}
}  // namespace

SuiteReport run_suite(const std::string& name, const SuiteOptions& o) {
  static const std::map<std::string, std::function<SuiteReport(const SuiteOptions&)>> suites = {
      {"kernel", kernel_suite},         {"laplacian", laplacian_suite},       {"stability", stability_suite},
      {"bandwidth", bandwidth_suite},   {"compare", compare_suite},           {"resolution", resolution_suite},
      {"length_scale", length_scale_suite}, {"readings", readings_suite},     {"tradeoff", tradeoff_suite},
      {"paper", paper_suite}};
  const std::vector<StudyRun> runs = study_runs(name, o);
  fs::create_directories(o.out / name);
  const std::size_t missing = unfinished(runs);
  if (o.jobs > 1 && !o.collect) make_runs_in_child_processes(runs, o);
  const std::size_t here = unfinished(runs);
  SuiteReport r = suites.at(name)(o);
  if (!runs.empty()) {
    std::string line = "solver runs: " + std::to_string(runs.size()) + ", " + std::to_string(runs.size() - missing) +
                       " found finished in the cache, ";
    if (o.collect) line += std::to_string(missing) + " not run (--collect)";
    else {
      if (o.jobs > 1) line += std::to_string(missing - here) + " made in " + std::to_string(o.jobs) + " child processes at once, ";
      line += std::to_string(here) + " made in this process";
    }
    r.lines.push_back(line);
  }
  return r;
}

namespace {

// continuous_moments.csv: the Wendland C2 moments by quadrature against their exact values, 2D and 3D.
void write_continuous_moments(const fs::path& dir, SuiteReport& r) {
  io::CsvWriter t(dir / "continuous_moments.csv", {"dim", "moment", "quadrature", "exact", "difference"});
  for (int dim : {2, 3}) {
    const ContinuousMoments m = continuous_moments(dim);
    const std::vector<std::tuple<std::string, double, double>> rows = {
        {"A0 = int W", m.zeroth, 1.0},         {"int x1 W", m.first, 0.0},
        {"int x1 x2 W", m.mixed, 0.0},         {"int x1^3 W", m.third, 0.0},
        {"A2/h^2", m.second, exact_second_moment(dim)}, {"A4/h^4", m.fourth, exact_fourth_moment(dim)}};
    double worst = 0.0;
    for (const auto& [name, q, e] : rows) {
      t.row({std::to_string(dim), name, number(q, 17), number(e, 17), number(q - e, 3)});
      worst = std::max(worst, std::abs(q - e));
    }
    r.lines.push_back(std::to_string(dim) + "D continuous moments (adaptive Gauss-Kronrod): A0 = " + number(m.zeroth, 16) +
                      ", A2/h^2 = " + number(m.second, 16) + " (exact " + (dim == 2 ? "5/36" : "2/15") +
                      "), A4/h^4 = " + number(m.fourth, 16) + " (exact " + (dim == 2 ? "7/792" : "4/495") +
                      "); largest deviation " + number(worst, 2));
  }
}

}  // namespace

SuiteReport kernel_suite(const SuiteOptions& o) {
  const fs::path dir = o.out / "kernel";
  SuiteReport r;
  write_continuous_moments(dir, r);
  const std::vector<std::string> columns = {"dim", "kh", "sum_minus_one", "second_over_A2_minus_one", "gradient_sum",
                                            "checkerboard_eigenvalue"};
  auto row = [](io::CsvWriter& t, const LatticeMoments& m) {
    t.row({double(m.dim), m.kh, m.sum - 1.0, m.second / exact_second_moment(m.dim) - 1.0, m.gradient_sum,
           m.checkerboard_eigenvalue});
  };
  {
    io::CsvWriter t(dir / "lattice_moments.csv", columns);
    for (int dim : {2, 3})
      for (double kh : {1.2, 1.3, 1.5, 2.0, 2.5}) {
        const LatticeMoments m = lattice_moments(dim, kh);
        row(t, m);
        r.lines.push_back(std::to_string(dim) + "D lattice, k_h = " + number(kh, 2) + ": sum W V - 1 = " +
                          number(m.sum - 1.0, 3) + ", discrete A2/A2 - 1 = " +
                          number(m.second / exact_second_moment(dim) - 1.0, 3) + ", |sum V grad W| = " +
                          number(m.gradient_sum, 1) + ", checkerboard eigenvalue of the Morris operator " +
                          number(m.checkerboard_eigenvalue, 4) + "/delta^2");
      }
  }
  {
    io::CsvWriter t(dir / "lattice_sweep.csv", columns);
    for (int dim : {2, 3})
      for (double kh = 1.0; kh <= 3.0 + 1e-9; kh += 0.02) row(t, lattice_moments(dim, kh));
  }
  r.files = {dir / "continuous_moments.csv", dir / "lattice_moments.csv", dir / "lattice_sweep.csv"};
  if (o.figures) {
    const fs::path sweep = dir / "lattice_sweep.csv";
    auto series = [&](const std::string& y, int dim, const std::string& title) {
      return io::rows_where({sweep, "kh", y, title}, "dim", dim, false);
    };
    io::Panel sums{"lattice sums against k_h = h/Δ (Wendland C2)", "k_h", "|deviation|", "",
                      {series("sum_minus_one", 2, "2D |Σ W V − 1|"), series("sum_minus_one", 3, "3D |Σ W V − 1|"),
                       series("second_over_A2_minus_one", 2, "2D |A2_h/A2 − 1|"),
                       series("second_over_A2_minus_one", 3, "3D |A2_h/A2 − 1|")}};
    sums.log_y = true;
    io::write_figure(dir / "lattice_moments.png", {sums});
    r.files.push_back(dir / "lattice_moments.png");
  }
  return r;
}

// The error at k_h = 6.4, where the lattice error has vanished, at h = 0.16, 0.08, 0.04: O(h²).
std::string laplacian_continuum_floor() {
  const double h[] = {0.16, 0.08, 0.04};
  double floor[3];
  for (int k = 0; k < 3; ++k) {
    LaplacianSetup setup;
    setup.cells = int(std::lround(6.4 / h[k]));  // k_h = 6.4, where the lattice error has vanished
    setup.h = h[k];
    floor[k] = morris_laplacian_error(setup).l2;
  }
  return "continuum floor at fixed h (k_h = 6.4): " + number(floor[0], 3) + ", " + number(floor[1], 3) + ", " +
         number(floor[2], 3) + " at h = 0.16, 0.08, 0.04: orders " +
         number(std::log(floor[0] / floor[1]) / std::log(2.0), 3) + ", " +
         number(std::log(floor[1] / floor[2]) / std::log(2.0), 3) + " (O(h^2))";
}

// The two panels of laplacian.png: refinement at fixed k_h, and at fixed h.
fs::path write_laplacian_figure(const fs::path& dir) {
  const fs::path csv = dir / "laplacian.csv";
  auto series = [&](int id, const std::string& x, const std::string& title) {
    return io::rows_where({csv, x, "l2_error", title}, "series", id);
  };
  io::Panel lattice{"Morris Laplacian, refinement at fixed k_h = 1.5", "Δ", "relative L2 error", "",
                    {series(1, "delta", "sine, lattice"), series(2, "delta", "quadratic, lattice"),
                     series(6, "delta", "sine, 5 % disorder"), series(7, "delta", "sine, 20 % disorder"),
                     series(8, "delta", "quadratic, free-surface row")}};
  lattice.log_x = lattice.log_y = true;
  io::Panel fixed{"sine, refinement at fixed h: the error falls to the continuum floor O(h²)", "k_h = h/Δ",
                  "relative L2 error", "",
                  {series(3, "kh", "h = 0.16"), series(4, "kh", "h = 0.08"), series(5, "kh", "h = 0.04")}};
  fixed.log_x = fixed.log_y = true;
  io::write_figure(dir / "laplacian.png", {lattice, fixed});
  return dir / "laplacian.png";
}

SuiteReport laplacian_suite(const SuiteOptions& o) {
  const fs::path dir = o.out / "laplacian";
  SuiteReport r;
  io::CsvWriter t(dir / "laplacian.csv",
                     {"series", "field", "cells", "delta", "h", "kh", "disorder", "l2_error", "max_error", "l2_order"});
  struct Series {
    int id;
    std::string what;
    TestField field;
    double disorder;
    double fixed_h;  // 0: fixed k_h = 1.5
    std::vector<int> cells;
  };
  const std::vector<Series> all = {
      {1, "sine, lattice, fixed k_h = 1.5", TestField::sine, 0.0, 0.0, {10, 20, 40, 80, 160}},
      {2, "quadratic, lattice, fixed k_h = 1.5 (interior)", TestField::quadratic, 0.0, 0.0, {10, 20, 40, 80, 160}},
      {3, "sine, lattice, fixed h = 0.16", TestField::sine, 0.0, 0.16, {10, 20, 40}},
      {4, "sine, lattice, fixed h = 0.08", TestField::sine, 0.0, 0.08, {20, 40, 80}},
      {5, "sine, lattice, fixed h = 0.04", TestField::sine, 0.0, 0.04, {40, 80, 160}},
      {6, "sine, 5 % disorder, fixed k_h = 1.5", TestField::sine, 0.05, 0.0, {10, 20, 40, 80, 160}},
      {7, "sine, 20 % disorder, fixed k_h = 1.5", TestField::sine, 0.20, 0.0, {10, 20, 40, 80, 160}},
      {8, "quadratic, free surface row, fixed k_h = 1.5", TestField::quadratic_surface, 0.0, 0.0, {10, 20, 40, 80, 160}}};
  for (const Series& s : all) {
    std::string errors, orders;
    double previous = 0.0, previous_delta = 0.0;
    for (int cells : s.cells) {
      LaplacianSetup setup;
      setup.field = s.field;
      setup.cells = cells;
      setup.h = s.fixed_h > 0.0 ? s.fixed_h : 1.5 / cells;
      setup.disorder = s.disorder;
      setup.seed = 20261214;
      const LaplacianError e = morris_laplacian_error(setup);
      const double order = previous > 0.0 ? std::log(previous / e.l2) / std::log(previous_delta / e.delta) : NAN;
      t.row({std::to_string(s.id), to_string(s.field), std::to_string(cells), number(e.delta, 6), number(e.h, 6),
             number(e.h / e.delta, 4), number(s.disorder, 2), number(e.l2, 6), number(e.max, 6), number(order, 3)});
      errors += (errors.empty() ? "" : ", ") + number(e.l2, 3);
      if (previous > 0.0) orders += (orders.empty() ? "" : ", ") + number(order, 2);
      previous = e.l2, previous_delta = e.delta;
    }
    r.lines.push_back(s.what + ": L2 errors " + errors + "; orders " + orders);
  }
  r.lines.push_back(laplacian_continuum_floor());
  r.lines.push_back("seed of the disordered lattices: 20261214");
  r.files = {dir / "laplacian.csv"};
  if (o.figures) r.files.push_back(write_laplacian_figure(dir));
  return r;
}

// The explicit gradient form's factor on the checkerboard mode against l/Δ (Eq. 33).
void checkerboard_table(const fs::path& dir, std::vector<std::string>& lines) {
  const std::vector<double> ratios = {0.25, 0.5, 0.59, 0.75, 0.83, 1.0, 1.5, 2.0, 2.5, 3.0};
  io::CsvWriter t(dir / "gradient_checkerboard.csv", {"l_over_delta", "interior_factor", "edge_factor"});
  std::string line;
  for (const CheckerboardFactor& f : checkerboard_factors(1.5, ratios)) {
    t.row({f.l_over_delta, f.interior, f.edge});
    line += (line.empty() ? "" : ", ") + number(f.l_over_delta, 2) + ": " + number(f.interior, 3);
  }
  const double lambda = lattice_moments(2, 1.5).checkerboard_eigenvalue;
  lines.push_back("explicit gradient form (Eq. 33) on the checkerboard mode, k_h = 1.5, factor 1 + l^2 lambda with lambda = " +
                  number(lambda, 4) + "/delta^2; l/delta: factor " + line);
  lines.push_back("the factor flips sign beyond l = " + number(1.0 / std::sqrt(-lambda), 3) +
                  " delta and amplifies particle noise (|factor| > 1) beyond l = " + number(std::sqrt(-2.0 / lambda), 3) +
                  " delta; l^2 = A2 is l = " + number(std::sqrt(5.0 * 1.5 * 1.5 / 36.0), 3) + " delta");
}

// The particle-scale roughness of ε̄ over ε_eq in Bentheim runs of the gradient model.
void gradient_noise_table(const SuiteOptions& o, const fs::path& dir, std::vector<std::string>& lines) {
  io::CsvWriter t(dir / "gradient_noise_in_run.csv",
                     {"l_over_delta", "roughness_ratio", "predicted_factor", "solver_factor"});
  for (double l : {0.5, 1.0, 3.0}) {
    std::vector<std::string> set = o.overrides;
    set.insert(set.end(), {"damage.model=\"gradient\"", "damage.driver=\"total\"", "damage.l_over_delta=" + number(l, 3)});
    const scene::Scene s = scene::load_scene(o.cases / "bentheim_notched.toml", set);
    const NoiseAmplification a = gradient_noise_in_run(s, 3000);
    t.row({a.l_over_delta, a.roughness_ratio, a.predicted, a.solver_factor});
    lines.push_back("Bentheim, gradient damage (driver total, to see eps_eq from the first step), l = " + number(l, 2) +
                    " delta, after 3000 steps: particle-scale roughness of eps_bar / of eps_eq = " +
                    number(a.roughness_ratio, 3) + " (checkerboard factor " + number(a.predicted, 3) +
                    "; the solver's check " + number(a.solver_factor, 3) + (a.solver_factor < 0.0 ? ", it warns)" : ", no warning)"));
  }
}

// The Courant limit of the elastic Bentheim scene: C0 up in steps of 0.1, then bisection.
void courant_table(const scene::Scene& base, const fs::path& dir, std::vector<std::string>& lines) {
  io::CsvWriter t(dir / "courant.csv", {"C0", "stable", "steps", "max_speed_over_wave_speed"});
  const long steps = 3000;
  double stable = 0.0, unstable = 0.0;
  std::string first_diagnostic;
  for (double c = 0.1; c <= 2.0 + 1e-9; c += 0.1) {
    const CourantTrial trial = courant_trial(base, c, steps);
    t.row({trial.courant, trial.stable ? 1.0 : 0.0, double(trial.steps), trial.max_speed_over_wave_speed});
    if (!trial.stable) {
      unstable = c, first_diagnostic = trial.diagnostic;
      break;
    }
    stable = c;
  }
  if (unstable > 0.0) {
    while (unstable - stable > 0.01) {
      const double c = 0.5 * (stable + unstable);
      const CourantTrial trial = courant_trial(base, c, steps);
      t.row({trial.courant, trial.stable ? 1.0 : 0.0, double(trial.steps), trial.max_speed_over_wave_speed});
      (trial.stable ? stable : unstable) = c;
      if (!trial.stable) first_diagnostic = trial.diagnostic;
    }
    lines.push_back("CFL, elastic Bentheim scene (damage and plasticity off), " + std::to_string(steps) +
                    " steps: stable at C0 = " + number(stable, 4) + ", unstable at C0 = " + number(unstable, 4) +
                    " (" + first_diagnostic + "); the paper uses C0 = 0.1, a margin of " + number(stable / 0.1, 2) + "x");
  } else {
    lines.push_back("CFL: the elastic Bentheim scene stays stable up to C0 = 2 over " + std::to_string(steps) + " steps");
  }
}

SuiteReport stability_suite(const SuiteOptions& o) {
  const fs::path dir = o.out / "stability";
  SuiteReport r;
  checkerboard_table(dir, r.lines);
  const scene::Scene base = scene::load_scene(o.cases / "bentheim_notched.toml", o.overrides);
  gradient_noise_table(o, dir, r.lines);
  courant_table(base, dir, r.lines);
  r.files = {dir / "gradient_checkerboard.csv", dir / "gradient_noise_in_run.csv", dir / "courant.csv"};
  if (o.figures) {
    const fs::path csv = dir / "gradient_checkerboard.csv";
    io::Panel p{"explicit gradient form on the particle-scale mode (k_h = 1.5)", "l/Δ", "factor on the checkerboard mode", "",
                   {{csv, "l_over_delta", "interior_factor", "interior", 1.0, 1.0, false, "", 0.0, true},
                    {csv, "l_over_delta", "edge_factor", "free-surface row (most negative)", 1.0, 1.0, false, "", 0.0, true}}};
    io::write_figure(dir / "gradient_checkerboard.png", {p});
    r.files.push_back(dir / "gradient_checkerboard.png");
  }
  return r;
}

SuiteReport bandwidth_suite(const SuiteOptions& o) {
  const fs::path dir = o.out / "bandwidth";
  SuiteReport r;
  io::CsvWriter t(dir / "synthetic_profiles.csv", {"sigma_mm", "noise", "baseline", "fwhm_true_mm", "fwhm_fit_mm",
                                                      "relative_error", "fwhm_fit_baseline_mm", "relative_error_baseline"});
  std::mt19937_64 random(20261214);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double fwhm_per_sigma = 2.0 * std::sqrt(2.0 * std::log(2.0));
  double worst_clean = 0.0, worst_noisy = 0.0, worst_baseline_plain = 0.0, worst_baseline_fit = 0.0;
  for (double sigma : {0.25e-3, 0.5e-3, 1.0e-3, 2.0e-3})
    for (double noise : {0.0, 0.01, 0.05})
      for (double baseline : {0.0, 0.2}) {
        std::vector<double> s, f;
        for (double y = 0.0; y <= 38.1e-3; y += 0.125e-3) {
          const double z = (y - 19.0e-3) / sigma;
          s.push_back(y);
          f.push_back(0.05 * (std::exp(-0.5 * z * z) + baseline + noise * normal(random)));
        }
        const GaussianFit plain = fit_gaussian(s, f), with = fit_gaussian(s, f, true);
        const double truth = fwhm_per_sigma * sigma;
        const double e_plain = plain.fwhm / truth - 1.0, e_with = with.fwhm / truth - 1.0;
        t.row({sigma * 1e3, noise, baseline, truth * 1e3, plain.fwhm * 1e3, e_plain, with.fwhm * 1e3, e_with});
        if (baseline > 0.0) {
          worst_baseline_plain = std::max(worst_baseline_plain, std::abs(e_plain));
          worst_baseline_fit = std::max(worst_baseline_fit, std::abs(e_with));
        } else {
          double& worst = noise == 0.0 ? worst_clean : worst_noisy;
          worst = std::max(worst, std::abs(e_plain));
        }
      }
  r.lines.push_back("Gaussian FWHM fit on synthetic profiles (sigma 0.25-2 mm, samples every 0.125 mm, seed 20261214): "
                    "largest relative error " + number(worst_clean, 2) + " without noise, " + number(worst_noisy, 2) +
                    " with 1-5 % noise");
  r.lines.push_back("with a baseline of 20 % of the peak: plain fit (docs/model.md section 7) off by up to " +
                    number(worst_baseline_plain, 2) + ", fit with a baseline term off by up to " + number(worst_baseline_fit, 2) +
                    " (crushband bandwidth prints both)");
  r.files = {dir / "synthetic_profiles.csv"};
  if (o.figures) {
    const fs::path csv = dir / "synthetic_profiles.csv";
    auto series = [&](const std::string& y, double baseline, const std::string& title) {
      return io::rows_where({csv, "fwhm_true_mm", y, title}, "baseline", baseline);
    };
    io::Panel p{"band width fit on synthetic Gaussian profiles (all noise levels)", "true FWHM [mm]",
                   "fitted FWHM [mm]", "",
                   {series("fwhm_fit_mm", 0.0, "no baseline, plain fit"), series("fwhm_fit_mm", 0.2, "baseline 20 %, plain fit"),
                    series("fwhm_fit_baseline_mm", 0.2, "baseline 20 %, fit with baseline")}};
    io::write_figure(dir / "synthetic_profiles.png", {p});
    r.files.push_back(dir / "synthetic_profiles.png");
  }
  return r;
}

}  // namespace crushband::verification
