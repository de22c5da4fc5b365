#include "crushband/verification/studies.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "crushband/fem/gradient_damage.hpp"
#include "crushband/io/csv.hpp"
#include "crushband/scene/scene.hpp"
#include "crushband/sph/run.hpp"
#include "crushband/verification/band_angles.hpp"

namespace crushband::verification {

namespace fs = std::filesystem;

namespace {

std::string text_of(const fs::path& file) {
  std::ostringstream s;
  s << std::ifstream(file).rdbuf();
  return s.str();
}

const std::vector<std::string> summary_columns = {"wall_seconds", "peak", "strain_at_peak", "final_strain", "steps",
                                                  "size", "max_quasi_static", "stopped"};

void write_summary(const CaseResult& r) {
  io::CsvWriter w(r.dir / "summary.csv", summary_columns);
  w.row({r.wall_seconds, r.peak, r.strain_at_peak, r.final_strain, double(r.steps), double(r.size),
         r.max_quasi_static, r.stopped ? 1.0 : 0.0});
}

void read_summary(CaseResult& r) {
  const auto t = io::read_csv(r.dir / "summary.csv");
  auto v = [&](const std::string& c) { return t.at(c).at(0); };
  r.wall_seconds = v("wall_seconds"), r.peak = v("peak"), r.strain_at_peak = v("strain_at_peak");
  r.final_strain = v("final_strain"), r.steps = long(v("steps")), r.size = long(v("size"));
  r.max_quasi_static = v("max_quasi_static"), r.stopped = v("stopped") != 0.0;
}

// A run folder is reused only when its run finished: summary.csv is written after the run
// returns, never for an interrupted one (which leaves curve.csv and, for the FEM, a checkpoint).
// The one place that decides it.
bool run_finished(const fs::path& dir) { return fs::exists(dir / "summary.csv"); }

// Runs of one case under different study settings live side by side.
std::string settings_suffix(const StudyCase& c, const SuiteOptions& o) {
  std::ostringstream s;
  if (o.final_strain) s << "_to" << 100.0 * *o.final_strain << "pct";
  if (o.speed_scale && !c.fem) s << "_speed" << *o.speed_scale;
  if (!o.overrides.empty()) {
    std::string all;
    for (const auto& v : o.overrides) all += v + ";";
    s << "_set" << std::hash<std::string>{}(all) % 1000000;
  }
  return s.str();
}

}  // namespace

std::vector<std::string> case_overrides(const StudyCase& c, const SuiteOptions& o) {
  std::vector<std::string> all = c.overrides;
  std::ostringstream v;
  v.precision(17);
  if (o.final_strain) {  // a shorter travel only: a scene that ends earlier keeps its own
    const double own = scene::load_scene(o.cases / c.scene, c.overrides).loading.final_strain;
    v << "loading.final_strain=" << std::min(own, *o.final_strain);
    all.push_back(v.str());
  }
  if (o.speed_scale && !c.fem) {
    v.str("");
    v << "sph.speed_scale=" << *o.speed_scale;
    all.push_back(v.str());
  }
  all.insert(all.end(), o.overrides.begin(), o.overrides.end());
  return all;
}

CaseResult run_case(const StudyCase& c, const SuiteOptions& o) {
  const scene::Scene s = scene::load_scene(o.cases / c.scene, case_overrides(c, o));
  CaseResult r;
  r.study = c;
  r.dir = (o.runs.empty() ? fs::path("out/runs") : o.runs) / (c.tag + settings_suffix(c, o));
  const bool same_scene = fs::exists(r.dir / "scene.toml") && text_of(r.dir / "scene.toml") == s.text;
  r.reused = same_scene && run_finished(r.dir);
  if (r.reused) read_summary(r);
  else {
    // A run stopped short of its summary (Ctrl-C, SIGTERM, a crash) continues from its checkpoint.
    const bool resume = same_scene && fs::exists(r.dir / (c.fem ? "checkpoint" : "checkpoint.h5"));
    // Otherwise the run replaces the folder's, under the folder's lock: never one that another
    // study is writing.
    const bool overwrite = !resume;
    if (c.fem) {
      const fem::RunSummary f = fem::run(s, {r.dir, o.figures, o.version, 0, false, resume, overwrite});
      if (f.interrupted) throw StudyInterrupted("interrupted in " + r.dir.string(), f.signal_number);
      r.wall_seconds = f.wall_seconds, r.peak = f.peak_differential_stress, r.strain_at_peak = f.strain_at_peak;
      r.final_strain = f.final_strain, r.steps = f.steps, r.size = long(f.dofs), r.stopped = f.stopped;
    } else {
      const sph::RunSummary p = sph::run(s, {r.dir, resume, -1, o.figures, o.version, overwrite});
      if (p.interrupted) throw StudyInterrupted("interrupted in " + r.dir.string(), p.stop_signal);
      r.wall_seconds = p.wall_seconds, r.peak = p.peak_differential_stress, r.strain_at_peak = p.strain_at_peak;
      r.final_strain = p.final_strain, r.steps = p.steps, r.size = p.domain_particles;
      r.max_quasi_static = p.max_quasi_static;
    }
    write_summary(r);
  }
  const double xs[] = {-6e-3, 0.0, 6e-3};
  r.bands = band_widths_of_run(r.dir, xs);
  int found = 0;
  for (const BandSection& b : r.bands)
    if (b.fit.found) r.mean_width += b.fit.fwhm, ++found;
  if (found) r.mean_width /= found;
  return r;
}

double first_band_strain(const fs::path& curve_csv, double fraction) {
  const auto t = io::read_csv(curve_csv);
  const auto& strain = t.at("axial_strain");
  const auto& crushed = t.at("crushed_fraction");
  for (std::size_t k = 0; k < strain.size(); ++k)
    if (crushed[k] >= fraction) return strain[k];
  return -1.0;
}

BandPattern band_pattern(std::span<const double> x, std::span<const double> y, std::span<const double> damage,
                         double spacing) {
  BandPattern b;
  const std::vector<std::size_t> crushed = crushed_particles(damage);
  b.crushed_fraction = damage.empty() ? 0.0 : double(crushed.size()) / double(damage.size());
  if (b.crushed_fraction < 0.005) return b.mode = "no band", b;
  const Strip best = fullest_strip(x, y, crushed, 4.0 * spacing);
  b.concentration = double(best.particles.size()) / double(crushed.size());
  b.angle_deg = std::abs(best.beta_deg);
  b.offset = best.offset;
  b.mode = b.crushed_fraction > 0.6  ? "whole specimen crushed"
           : b.angle_deg < 15.0      ? "horizontal compaction band"
           : b.angle_deg < 50.0      ? "shear-enhanced compaction band"
                                     : "steep shear band";
  return b;
}

std::string mode_category(const std::string& paper_mode) {
  if (paper_mode.find("steep") != std::string::npos) return "steep shear band";
  if (paper_mode.find("shear-enhanced") != std::string::npos) return "shear-enhanced compaction band";
  if (paper_mode.find("horizontal") != std::string::npos) return "horizontal compaction band";
  return paper_mode;
}

}  // namespace crushband::verification
