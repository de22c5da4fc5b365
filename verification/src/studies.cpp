#include "crushband/verification/studies.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "crushband/fem/gradient_damage.hpp"
#include "crushband/io/csv.hpp"
#include "crushband/io/errors.hpp"
#include "crushband/io/run_folder.hpp"
#include "crushband/io/run_summary.hpp"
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

// Where a run stands in its cache folder: finished (reused), interrupted with a checkpoint
// (resumed), or absent, of another scene, or stopped without a checkpoint (made afresh).
enum class RunState { finished, resumable, fresh };

// Finished or, for the FEM, stopped at the minimum load step: summary.json says so once the run
// has returned, never for an interrupted or killed one. A record this version cannot read is
// not trusted. The one place that decides it.
bool run_finished(const fs::path& dir) {
  try {
    const std::string status = io::read_run_record(dir / "summary.json").status;
    return status == "finished" || status == "stopped";
  } catch (const io::FormatError&) {
    return false;
  }
}

RunState run_state(const fs::path& dir, const scene::Scene& s, bool fem) {
  if (!fs::exists(dir / "scene.toml") || !scene::same_run_scene(text_of(dir / "scene.toml"), s, fem)) return RunState::fresh;
  if (run_finished(dir)) return RunState::finished;
  return fs::exists(dir / (fem ? "checkpoint" : "checkpoint.h5")) ? RunState::resumable : RunState::fresh;
}

scene::Scene case_scene(const StudyCase& c, const SuiteOptions& o) {
  return scene::load_scene(o.cases / c.scene, case_overrides(c, o));
}

// The run made in this process; a fresh one replaces the folder's, under the folder's lock:
// never one that another study is writing.
void make_run(const StudyCase& c, const SuiteOptions& o, const scene::Scene& s, const fs::path& dir, bool resume) {
  if (c.fem) {
    const fem::RunSummary f = fem::run(s, {dir, o.figures, o.version, 0, false, resume, !resume, o.commit});
    if (f.interrupted) throw StudyInterrupted("interrupted in " + dir.string(), f.signal_number);
  } else {
    const sph::RunSummary p = sph::run(s, {dir, resume, -1, o.figures, o.version, !resume, o.commit});
    if (p.interrupted) throw StudyInterrupted("interrupted in " + dir.string(), p.stop_signal);
  }
}

// The measures of the finished run in r.dir; the SPH's size is its specimen particles (the rows
// of final_particles.csv), the FEM's its dofs.
void read_result(CaseResult& r) {
  const io::RunRecord f = io::read_run_record(r.dir / "summary.json");
  r.wall_seconds = f.wall_seconds, r.peak = f.peak_differential_stress, r.strain_at_peak = f.strain_at_peak;
  r.final_strain = f.final_strain, r.steps = f.steps, r.max_quasi_static = f.max_ekin_over_wext;
  r.stopped = f.status == "stopped";
  r.size = r.study.fem ? f.size : long(io::read_csv(r.dir / "final_particles.csv").at("x").size());
}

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

// Whether the members' coordinates c reach within `margin` of the smallest and of the largest of all c.
bool reaches_both_ends(std::span<const double> c, std::span<const std::size_t> members, double margin) {
  if (c.empty() || members.empty()) return false;
  const auto [low, high] = std::minmax_element(c.begin(), c.end());
  const auto [first, last] =
      std::minmax_element(members.begin(), members.end(), [&](std::size_t a, std::size_t b) { return c[a] < c[b]; });
  return c[*first] <= *low + margin && c[*last] >= *high - margin;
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

fs::path run_dir(const StudyCase& c, const SuiteOptions& o) {
  return (o.runs.empty() ? fs::path("out/runs") : o.runs) / (c.tag + settings_suffix(c, o));
}

CaseResult run_case(const StudyCase& c, const SuiteOptions& o) {
  const scene::Scene s = case_scene(c, o);
  CaseResult r;
  r.study = c;
  r.dir = run_dir(c, o);
  const RunState state = run_state(r.dir, s, c.fem);
  r.reused = state == RunState::finished;
  if (!r.reused) make_run(c, o, s, r.dir, state == RunState::resumable);
  read_result(r);
  const double xs[] = {-6e-3, 0.0, 6e-3};
  r.bands = band_widths_of_run(r.dir, xs);
  int found = 0;
  for (const BandSection& b : r.bands)
    if (b.fit.found) r.mean_width += b.fit.fwhm, ++found;
  if (found) r.mean_width /= found;
  return r;
}

std::optional<CaseResult> finished_case(const StudyCase& c, const SuiteOptions& o) {
  if (run_state(run_dir(c, o), case_scene(c, o), c.fem) != RunState::finished) return std::nullopt;
  return run_case(c, o);
}

std::vector<std::string> run_command(const StudyRun& run) {
  const StudyCase& c = run.study;
  const SuiteOptions& o = run.options;
  const fs::path dir = run_dir(c, o);
  const RunState state = run_state(dir, case_scene(c, o), c.fem);
  if (state == RunState::finished) return {};
  std::vector<std::string> args = {c.fem ? "fem" : "run"};
  if (state == RunState::resumable) args.insert(args.end(), {"--resume", dir.string()});
  else {
    args.insert(args.end(), {(o.cases / c.scene).string(), "--out", dir.string()});
    for (const std::string& v : case_overrides(c, o)) args.insert(args.end(), {"--set", v});
    if (io::holds_run(dir)) args.push_back("--overwrite");
  }
  if (!o.figures) args.push_back("--no-figures");
  return args;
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
  b.crushed_fraction = crushed_fraction(damage);
  if (b.crushed_fraction < no_band_below_crushed_fraction) return b.mode = "no band", b;
  const Strip best = fullest_strip(x, y, crushed, 4.0 * spacing);
  b.concentration = double(best.particles.size()) / double(crushed.size());
  b.angle_deg = std::abs(best.beta_deg);
  b.offset = best.offset;
  b.crosses_specimen = reaches_both_ends(x, best.particles, 2.0 * spacing) ||  // side to side
                       reaches_both_ends(y, best.particles, 2.0 * spacing);    // platen to platen (steep)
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
  if (paper_mode.find("neck") != std::string::npos) return "horizontal compaction band";  // Bentheim's θ study
  return paper_mode;
}

}  // namespace crushband::verification
