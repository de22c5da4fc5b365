// The studies that run the solvers: SPH against FEM, the paper's resolution and length-scale
// studies of Bentheim, the open readings of the model, and the speed–accuracy trade-off. The
// paper's figures come from cases/paper/figures.toml (load_paper), by group name.
#include <algorithm>
#include <cmath>
#include <map>

#include "crushband/io/csv.hpp"
#include "crushband/io/gnuplot.hpp"
#include "crushband/scene/scene.hpp"
#include "crushband/verification/compare.hpp"
#include "crushband/verification/paper.hpp"
#include "crushband/verification/studies.hpp"
#include "crushband/verification/suite_text.hpp"
#include "crushband/verification/suites.hpp"

namespace crushband::verification {

namespace fs = std::filesystem;

namespace {

const StudyCase bentheim_sph{"bentheim_notched", "bentheim_notched.toml", {}};
const StudyCase bentheim_fem{"bentheim_notched_fem", "bentheim_notched.toml", {}, true};

std::string travel_note(const SuiteOptions& o) {
  std::string note;
  if (o.final_strain) note += "platen travel shortened to gamma_a = " + number(100.0 * *o.final_strain, 3) + " %";
  if (o.speed_scale) note += (note.empty() ? "" : "; ") + std::string("SPH speed scale ") + number(*o.speed_scale, 4);
  for (const auto& s : o.overrides) note += (note.empty() ? "" : "; ") + s;
  return note.empty() ? "as the scenes give them" : note;
}

// The paper's band width of the shipped Bentheim scene (Δ = 0.5 mm in its resolution study).
double neck_band_width_mm(const PaperFigures& paper) {
  const auto& r = paper.bentheim_resolution;
  for (std::size_t k = 0; k < r.delta_mm.size(); ++k)
    if (r.delta_mm[k] == 0.5) return r.band_width_mm[k];
  throw scene::InputError("paper/figures.toml: [bentheim.resolution] has no delta_mm = 0.5, the shipped scene's spacing");
}

std::string widths_text(const CaseResult& r) {
  std::string t;
  for (const BandSection& b : r.bands) {
    if (!t.empty()) t += '/';
    t += b.fit.found ? number(b.fit.fwhm * 1e3, 3) : std::string("-");
  }
  return t;
}

// The mean FWHM, empty when no section holds a band.
std::string mean_width_cell(const CaseResult& r) { return r.mean_width > 0.0 ? number(r.mean_width * 1e3, 4) : ""; }

std::string width_cell(const CaseResult& r, std::size_t k) {
  return k < r.bands.size() && r.bands[k].fit.found ? number(r.bands[k].fit.fwhm * 1e3, 4) : "";
}

// Force curves of several runs in one PNG.
void plot_runs(const fs::path& png, const std::string& title, const std::vector<std::pair<CaseResult, std::string>>& runs) {
  io::Panel p{title, "axial strain γ_a [%]", "q_d [MPa]", "", {}};
  for (const auto& [r, label] : runs)
    p.series.push_back({r.dir / "curve.csv", "axial_strain", "differential_stress", label, 100.0, 1e-6});
  io::write_figure(png, {p});
}

}  // namespace

SuiteReport compare_suite(const SuiteOptions& o) {
  const fs::path dir = o.out / "compare";
  SuiteReport r;
  const CaseResult sph = run_case(bentheim_sph, o), fem = run_case(bentheim_fem, o);
  const CurveComparison c = compare_curves(read_curve(sph.dir / "curve.csv"), read_curve(fem.dir / "curve.csv"));
  io::CsvWriter t(dir / "compare.csv", {"solver", "run", "wall_s", "size", "peak_MPa", "strain_at_peak_pct",
                                           "final_strain_pct", "fwhm_x-6_mm", "fwhm_x0_mm", "fwhm_x+6_mm", "mean_fwhm_mm"});
  for (const CaseResult* x : {&sph, &fem})
    t.row({x->study.fem ? "FEM" : "SPH", x->dir.string(), number(x->wall_seconds, 4), std::to_string(x->size),
           number(x->peak * 1e-6, 5), number(100.0 * x->strain_at_peak, 4), number(100.0 * x->final_strain, 4),
           width_cell(*x, 0), width_cell(*x, 1), width_cell(*x, 2), mean_width_cell(*x)});
  r.lines.push_back("Bentheim notched (" + travel_note(o) + "): SPH peak " + number(sph.peak * 1e-6, 4) + " MPa at " +
                    number(100.0 * sph.strain_at_peak, 3) + " %, FEM " + number(fem.peak * 1e-6, 4) + " MPa at " +
                    number(100.0 * fem.strain_at_peak, 3) + " % (FEM " + (fem.stopped ? "stopped at the minimum load step at " : "ran to ") +
                    number(100.0 * fem.final_strain, 3) + " %); (SPH - FEM)/FEM = " + number(100.0 * c.relative_peak_difference, 3) +
                    " %; RMS distance over " + number(100.0 * c.common_from, 3) + "-" + number(100.0 * c.common_to, 3) +
                    " %: " + number(c.rms_distance * 1e-6, 3) + " MPa");
  r.lines.push_back("band FWHM at x = -6/0/+6 mm: SPH " + widths_text(sph) + " mm, FEM " + widths_text(fem) +
                    " mm (paper " + number(neck_band_width_mm(load_paper(paper_figures_file(o.cases))), 3) + " mm)");
  r.files = {dir / "compare.csv"};
  if (o.figures) {
    plot_curves(dir / "compare.png", sph.dir / "curve.csv", "SPH", fem.dir / "curve.csv", "FEM");
    r.files.push_back(dir / "compare.png");
  }
  return r;
}

namespace {

// One Bentheim study: rows of (the varied value, run), widths beside the paper's.
struct StudyRow {
  double value;
  StudyCase study;
  double paper_width_mm;
  long paper_particles = 0;
};

SuiteReport bentheim_study(const SuiteOptions& o, const std::string& name, const std::string& what,
                           const std::string& column, const std::vector<StudyRow>& rows) {
  const fs::path dir = o.out / name;
  SuiteReport r;
  io::CsvWriter t(dir / (name + ".csv"),
                     {column, "particles", "paper_particles", "fwhm_x-6_mm", "fwhm_x0_mm", "fwhm_x+6_mm", "mean_fwhm_mm",
                      "paper_fwhm_mm", "peak_MPa", "strain_at_peak_pct", "final_strain_pct", "max_ekin_over_wext",
                      "wall_s", "run", "settings"});
  std::vector<std::pair<CaseResult, std::string>> runs;
  for (const StudyRow& row : rows) {
    const CaseResult c = run_case(row.study, o);
    t.row({number(row.value, 5), std::to_string(c.size), row.paper_particles ? std::to_string(row.paper_particles) : "",
           width_cell(c, 0), width_cell(c, 1), width_cell(c, 2), mean_width_cell(c),
           number(row.paper_width_mm, 4), number(c.peak * 1e-6, 5), number(100.0 * c.strain_at_peak, 4),
           number(100.0 * c.final_strain, 4), number(c.max_quasi_static, 3), number(c.wall_seconds, 4),
           c.dir.string(), travel_note(o)});
    r.lines.push_back(what + " " + number(row.value, 4) + ": " + std::to_string(c.size) + " particles, FWHM " +
                      widths_text(c) + " mm (mean " + (c.mean_width > 0.0 ? mean_width_cell(c) : std::string("no band")) + ", paper " +
                      number(row.paper_width_mm, 3) + "), peak " + number(c.peak * 1e-6, 4) + " MPa at " +
                      number(100.0 * c.strain_at_peak, 3) + " %" + (c.reused ? " (run reused)" : ""));
    runs.push_back({c, what + " " + number(row.value, 4)});
  }
  r.lines.push_back("settings: " + travel_note(o));
  r.files = {dir / (name + ".csv")};
  if (o.figures) {
    const fs::path csv = dir / (name + ".csv");
    io::Panel widths{"band width (mean Gaussian FWHM of ε^p_{acc} at x = −6, 0, +6 mm)", io::plain_text(column), "FWHM [mm]", "",
                        {{csv, column, "mean_fwhm_mm", "crushband SPH", 1.0, 1.0, false, "", 0.0, true},
                         {csv, column, "paper_fwhm_mm", "paper", 1.0, 1.0, false, "", 0.0, true}}};
    io::write_figure(dir / (name + ".png"), {widths});
    plot_runs(dir / (name + "_curves.png"), "differential stress, " + io::plain_text(name) + " study", runs);
    r.files.insert(r.files.end(), {dir / (name + ".png"), dir / (name + "_curves.png")});
  }
  return r;
}

}  // namespace

namespace {

std::vector<StudyRow> resolution_rows(const SuiteOptions& o) {
  const auto paper = load_paper(paper_figures_file(o.cases)).bentheim_resolution;  // h = 0.75 mm fixed, integral damage
  std::vector<StudyRow> rows;
  for (std::size_t k = 0; k < paper.delta_mm.size(); ++k) {
    const double delta = paper.delta_mm[k], kh = paper.k_h[k];
    StudyCase c = delta == 0.5 ? bentheim_sph
                               : StudyCase{"resolution_delta" + number(delta, 3), "bentheim_notched.toml",
                                           {"sph.delta=" + number(delta * 1e-3, 6), "sph.kh=" + number(kh, 6)}};
    rows.push_back({delta, c, paper.band_width_mm[k], long(paper.particles[k])});
  }
  return rows;
}

std::vector<StudyRow> length_scale_rows(const SuiteOptions& o) {
  const auto paper = load_paper(paper_figures_file(o.cases)).bentheim_length_scale;  // gradient damage, h = 0.75 mm, Δ = 0.5 mm
  std::vector<StudyRow> rows;
  for (std::size_t k = 0; k < paper.l_over_delta.size(); ++k) {
    const double ratio = paper.l_over_delta[k];
    rows.push_back({ratio,
                    {"length_l" + number(ratio, 3), "bentheim_notched.toml",
                     {"damage.model=\"gradient\"", "damage.l_over_delta=" + number(ratio, 4)}},
                    paper.band_width_mm[k]});
  }
  return rows;
}

}  // namespace

std::vector<StudyCase> resolution_cases(const SuiteOptions& o) {
  std::vector<StudyCase> cases;
  for (const StudyRow& row : resolution_rows(o)) cases.push_back(row.study);
  return cases;
}

std::vector<StudyCase> length_scale_cases(const SuiteOptions& o) {
  std::vector<StudyCase> cases;
  for (const StudyRow& row : length_scale_rows(o)) cases.push_back(row.study);
  return cases;
}

SuiteReport resolution_suite(const SuiteOptions& o) {
  return bentheim_study(o, "resolution", "delta [mm]", "delta_mm", resolution_rows(o));
}

SuiteReport length_scale_suite(const SuiteOptions& o) {
  return bentheim_study(o, "length_scale", "l/delta", "l_over_delta", length_scale_rows(o));
}

namespace {

struct Reading {
  std::string name;
  std::vector<std::string> set;
};

const std::vector<Reading>& readings() {
  // Every reading names all three keys, so the suite measures the same runs whatever the shipped scenes say.
  const auto keys = [](const char* driver, const char* reference, const char* form) {
    return std::vector<std::string>{std::string("damage.driver=\"") + driver + "\"",
                                    std::string("damage.strain_reference=\"") + reference + "\"",
                                    std::string("damage.stress_form=\"") + form + "\""};
  };
  static const std::vector<Reading> all = {{"plastic", keys("plastic", "stress_free", "secant")},
                                           {"total_stress_free", keys("total", "stress_free", "secant")},
                                           {"total_initial", keys("total", "initial", "secant")},
                                           {"gated_stress_free", keys("gated", "stress_free", "secant")},
                                           {"plastic_incremental", keys("plastic", "stress_free", "incremental")}};
  return all;
}

const std::vector<std::string> tuffeau_scenes = {"1p0", "1p5", "2p5", "3p25", "4p0", "5p0", "6p0"};  // as confining

StudyCase tuffeau_case(const std::string& scene, const Reading& reading) {
  return {"tuffeau_" + scene + "_" + reading.name, "tuffeau_" + scene + ".toml", reading.set};
}

StudyCase bentheim_case(const Reading& reading) {
  return {"bentheim_notched_" + reading.name, "bentheim_notched.toml", reading.set};
}

}  // namespace

namespace {

// What the readings suite needs of the paper and the shipped scenes, read once.
struct ReadingsContext {
  std::vector<std::string> paper_mode;
  std::vector<double> confining;
  std::map<std::string, double> paper_first_band;  // by Tuffeau scene
  double paper_angle_2p5 = 0.0, paper_neck_width_mm = 0.0;
};

ReadingsContext readings_context(const SuiteOptions& o) {
  const PaperFigures figures = load_paper(paper_figures_file(o.cases));
  ReadingsContext c{figures.tuffeau_modes.mode, figures.tuffeau_modes.confining_MPa,
                    {{"2p5", 1e-2 * figures.tuffeau_bands_2p5.first_band_pct},
                     {"4p0", 1e-2 * figures.tuffeau_bands_4p0.first_band_pct}},
                    figures.tuffeau_bands_2p5.band_angle_deg, neck_band_width_mm(figures)};
  if (c.confining.size() != tuffeau_scenes.size())
    throw scene::InputError(paper_figures_file(o.cases).string() + ": [tuffeau.modes] must list the " +
                            std::to_string(tuffeau_scenes.size()) + " shipped Tuffeau confinements");
  return c;
}

// The name of the reading the shipped Bentheim scene uses.
std::string shipped_reading(const SuiteOptions& o) {
  const material::ModelOptions shipped = scene::load_scene(o.cases / "bentheim_notched.toml").model.options;
  for (const Reading& candidate : readings()) {
    const material::ModelOptions m = scene::load_scene(o.cases / "bentheim_notched.toml", candidate.set).model.options;
    if (m.driver == shipped.driver && m.strain_reference == shipped.strain_reference && m.stress_form == shipped.stress_form)
      return candidate.name;
  }
  return "none of these";
}

// One reading on the Tuffeau series: modes matched, onset errors and the −2.5 MPa band angle.
struct TuffeauScore {
  int matched = 0;
  double onset_error = 0.0, angle_2p5 = NAN;
  std::map<std::string, double> onset;
};

TuffeauScore score_tuffeau_series(const Reading& reading, const ReadingsContext& ctx, const SuiteOptions& o,
                                  io::CsvWriter& runs) {
  TuffeauScore t;
  for (std::size_t k = 0; k < tuffeau_scenes.size(); ++k) {
    const std::string& scene = tuffeau_scenes[k];
    const CaseResult c = run_case(tuffeau_case(scene, reading), o);
    const std::optional<BandPattern> crossed = crossing_pattern(c.dir);  // the paper's modes are of that stage
    const BandPattern b = crossed.value_or(BandPattern{});
    const std::string mode = crossed ? b.mode : no_crossing_mode;
    const auto cell = [&](double v) { return crossed ? number(v, 3) : std::string(); };
    const double first = first_band_strain(c.dir / "curve.csv");
    const bool match = mode == mode_category(ctx.paper_mode[k]);
    t.matched += match;
    if (scene == "2p5") t.angle_2p5 = crossed ? b.angle_deg : NAN;
    const auto paper = ctx.paper_first_band.find(scene);
    if (paper != ctx.paper_first_band.end()) {
      t.onset[scene] = first < 0.0 ? NAN : first - paper->second;
      t.onset_error += first < 0.0 ? 1.0 : std::abs(first - paper->second);
    }
    runs.row({reading.name, "tuffeau_" + scene, number(ctx.confining[k], 3), first < 0.0 ? "" : number(100.0 * first, 4),
              paper != ctx.paper_first_band.end() ? number(100.0 * paper->second, 3) : "", mode, ctx.paper_mode[k],
              match ? "yes" : "no", cell(b.angle_deg), cell(b.concentration), cell(b.crushed_fraction),
              number(c.peak * 1e-6, 4), mean_width_cell(c), (c.dir / "final_state.png").string()});
  }
  return t;
}

// One reading on the Bentheim scene: its band, and whether it is horizontal through the neck.
std::pair<CaseResult, BandPattern> bentheim_reading(const Reading& reading, const SuiteOptions& o, io::CsvWriter& runs,
                                                    bool& neck) {
  const CaseResult c = run_case(bentheim_case(reading), o);
  const auto particles = io::read_csv(c.dir / "final_particles.csv");
  const scene::Scene s = scene::load_scene(c.dir / "scene.toml");
  const BandPattern b = band_pattern(particles.at("x"), particles.at("y"), particles.at("damage"), s.sph->spacing);
  neck = b.mode == "horizontal compaction band" && std::abs(b.offset - 0.5 * s.geometry.height) < 2.0e-3;
  const double first = first_band_strain(c.dir / "curve.csv");
  runs.row({reading.name, "bentheim_notched", "-250", first < 0.0 ? "" : number(100.0 * first, 4), "",
            b.mode, "single compaction band through the neck", neck ? "yes" : "no", number(b.angle_deg, 3),
            number(b.concentration, 3), number(b.crushed_fraction, 3), number(c.peak * 1e-6, 4),
            mean_width_cell(c), (c.dir / "final_state.png").string()});
  return {c, b};
}

}  // namespace

SuiteReport readings_suite(const SuiteOptions& o) {
  const fs::path dir = o.out / "readings";
  SuiteReport r;
  const ReadingsContext ctx = readings_context(o);
  io::CsvWriter runs(dir / "readings_runs.csv",
                        {"reading", "scene", "confining_MPa", "first_band_strain_pct", "paper_first_band_pct", "mode_when_crossed",
                         "paper_mode", "match", "band_angle_deg", "concentration", "crushed_fraction", "peak_MPa",
                         "mean_fwhm_mm", "map"});
  io::CsvWriter score(dir / "readings_score.csv",
                         {"reading", "modes_matched_of_7", "onset_error_2p5_pct", "onset_error_4p0_pct",
                          "angle_2p5_deg", "angle_error_2p5_deg", "bentheim_neck_band", "bentheim_fwhm_mm",
                          "bentheim_fwhm_over_paper", "bentheim_peak_MPa", "score"});
  std::string winner;
  double best = -1.0, best_onset = INFINITY;
  for (const Reading& reading : readings()) {
    TuffeauScore t = score_tuffeau_series(reading, ctx, o, runs);
    bool neck = false;
    const auto [c, b] = bentheim_reading(reading, o, runs, neck);
    // Score: Tuffeau modes matched plus one for the neck band; ties go to the smaller onset error.
    const double points = t.matched + (neck ? 1.0 : 0.0);
    score.row({reading.name, std::to_string(t.matched), number(100.0 * t.onset["2p5"], 3), number(100.0 * t.onset["4p0"], 3),
               number(t.angle_2p5, 3), number(t.angle_2p5 - ctx.paper_angle_2p5, 3), neck ? "yes" : "no",
               mean_width_cell(c), c.mean_width > 0.0 ? number(c.mean_width * 1e3 / ctx.paper_neck_width_mm, 3) : "",
               number(c.peak * 1e-6, 4), number(points, 2)});
    r.lines.push_back(reading.name + ": Tuffeau modes matched " + std::to_string(t.matched) + "/7, first band at -2.5/-4 MPa " +
                      number(100.0 * t.onset["2p5"], 3) + "/" + number(100.0 * t.onset["4p0"], 3) +
                      " % from the paper's, band angle at -2.5 MPa " + number(t.angle_2p5, 3) + " deg (paper " +
                      number(ctx.paper_angle_2p5, 3) + "); Bentheim " + b.mode + (neck ? " through the neck" : "") +
                      ", FWHM " + mean_width_cell(c) + " mm (paper " + number(ctx.paper_neck_width_mm, 3) + "), peak " +
                      number(c.peak * 1e-6, 4) + " MPa");
    if (points > best || (points == best && t.onset_error < best_onset)) best = points, best_onset = t.onset_error, winner = reading.name;
  }
  const std::string shipped = shipped_reading(o);
  r.lines.push_back("measured winner: " + winner + " (score " + number(best, 2) + " of 8); the shipped scenes' reading is " +
                    shipped + (winner == shipped ? ", which the measurement supports" : ": the measurement does not support it"));
  r.lines.push_back("settings: " + travel_note(o) + "; maps: final_state.png of every run (readings_runs.csv, column map)");
  r.files = {dir / "readings_runs.csv", dir / "readings_score.csv"};
  return r;
}

namespace {

struct Setting {
  int family;  // 0: SPH time scaling, 1: SPH resolution, 2: FEM element size, 3: SPH time step C0
  std::string label;
  StudyCase study;
};

// The SPH at the Courant number C0 (sph.C0), the scene's plastic driver.
Setting courant_setting(const std::string& c0) {
  return {3, "C0 " + c0, {"tradeoff_C0_" + c0, "bentheim_notched.toml", {"sph.C0=" + c0}}};
}

// The SPH and the FEM settings, each list ending with its reference (the finest run).
const std::vector<std::vector<Setting>>& tradeoff_settings() {
  static const std::vector<std::vector<Setting>> all = {
      {{0, "speed x4000", {"tradeoff_speed4000", "bentheim_notched.toml", {"sph.speed_scale=4000.0"}}},
       {0, "speed x2000", {"tradeoff_speed2000", "bentheim_notched.toml", {"sph.speed_scale=2000.0"}}},
       {1, "delta 1.0 mm", {"tradeoff_delta1.0", "bentheim_notched.toml", {"sph.delta=1.0e-3"}}},
       {1, "delta 0.75 mm", {"tradeoff_delta0.75", "bentheim_notched.toml", {"sph.delta=0.75e-3"}}},
       {0, "delta 0.5 mm, speed x1000 (reference)", bentheim_sph}},
      {{2, "h_e 2 mm", {"tradeoff_fem2.0", "bentheim_notched.toml", {"fem.element_size=2.0e-3"}, true}},
       {2, "h_e 1 mm", {"tradeoff_fem1.0", "bentheim_notched.toml", {"fem.element_size=1.0e-3"}, true}},
       {2, "h_e 0.5 mm (reference)", bentheim_fem}},
      {courant_setting("1.0"), courant_setting("0.5"), courant_setting("0.25"),
       {3, "C0 0.1, the scene's (reference)", bentheim_sph}}};
  return all;
}

SuiteOptions tradeoff_options(const SuiteOptions& options) {
  SuiteOptions o = options;
  o.speed_scale.reset();  // the speed scale is what this study varies
  return o;
}

}  // namespace

SuiteReport tradeoff_suite(const SuiteOptions& options) {
  const SuiteOptions o = tradeoff_options(options);
  const fs::path dir = o.out / "tradeoff";
  SuiteReport r;
  io::CsvWriter t(dir / "tradeoff.csv", {"family", "solver", "setting", "wall_s", "size", "steps", "peak_MPa",
                                            "strain_at_peak_pct", "peak_error", "curve_rms_MPa", "curve_rms_over_peak",
                                            "final_strain_pct", "run"});
  for (const std::vector<Setting>& settings : tradeoff_settings()) {
    const bool fem = settings.back().study.fem;
    const CaseResult reference = run_case(settings.back().study, o);
    const Curve ref_curve = read_curve(reference.dir / "curve.csv");
    for (const Setting& s : settings) {
      const CaseResult c = &s == &settings.back() ? reference : run_case(s.study, o);
      const CurveComparison d = compare_curves(read_curve(c.dir / "curve.csv"), ref_curve);
      t.row({std::to_string(s.family), fem ? "FEM" : "SPH", s.label, number(c.wall_seconds, 4), std::to_string(c.size),
             std::to_string(c.steps), number(c.peak * 1e-6, 5), number(100.0 * c.strain_at_peak, 4),
             number(d.relative_peak_difference, 4), number(d.rms_distance * 1e-6, 4), number(d.rms_distance / reference.peak, 4),
             number(100.0 * c.final_strain, 4), c.dir.string()});
      r.lines.push_back(std::string(fem ? "FEM " : "SPH ") + s.label + ": " + number(c.wall_seconds, 4) + " s, " +
                        std::to_string(c.size) + (fem ? " dofs, " : " particles, ") + std::to_string(c.steps) +
                        (fem ? " load steps" : " steps") + ", peak " + number(c.peak * 1e-6, 4) + " MPa (" +
                        number(100.0 * d.relative_peak_difference, 3) + " % from the reference), curve RMS " +
                        number(d.rms_distance * 1e-6, 3) + " MPa" +
                        (c.stopped ? ", stopped at the minimum load step at " + number(100.0 * c.final_strain, 3) + " %" : ""));
    }
  }
  r.lines.push_back("settings: " + travel_note(o) + "; errors against the finest run of the same solver");
  r.files = {dir / "tradeoff.csv"};
  if (o.figures) {
    const fs::path csv = dir / "tradeoff.csv";
    auto series = [&](int family, const std::string& y, const std::string& title) {
      return io::rows_where({csv, "wall_s", y, title}, "family", family);
    };
    io::Panel p{"speed against accuracy, Bentheim notched (errors against each solver's finest run)", "wall time [s]",
                   "relative error", "",
                   {series(0, "peak_error", "SPH time scaling: |peak error|"),
                    series(0, "curve_rms_over_peak", "SPH time scaling: curve RMS / peak"),
                    series(1, "peak_error", "SPH resolution: |peak error|"),
                    series(1, "curve_rms_over_peak", "SPH resolution: curve RMS / peak"),
                    series(2, "peak_error", "FEM element size: |peak error|"),
                    series(2, "curve_rms_over_peak", "FEM element size: curve RMS / peak"),
                    series(3, "peak_error", "SPH time step C0: |peak error|"),
                    series(3, "curve_rms_over_peak", "SPH time step C0: curve RMS / peak")}};
    p.log_x = p.log_y = true;
    io::write_figure(dir / "tradeoff.png", {p});
    r.files.push_back(dir / "tradeoff.png");
  }
  return r;
}

std::vector<StudyRun> study_runs(const std::string& suite, const SuiteOptions& o) {
  require_suite(suite);
  std::vector<StudyRun> runs;
  const auto add = [&](const StudyCase& c, const SuiteOptions& options) {  // once each: families share references
    if (std::none_of(runs.begin(), runs.end(), [&](const StudyRun& r) { return r.study.tag == c.tag; }))
      runs.push_back({c, options});
  };
  if (suite == "compare") add(bentheim_sph, o), add(bentheim_fem, o);
  for (const StudyRow& row : suite == "resolution" ? resolution_rows(o)
                             : suite == "length_scale" ? length_scale_rows(o)
                                                       : std::vector<StudyRow>{})
    add(row.study, o);
  if (suite == "readings")
    for (const Reading& reading : readings()) {
      for (const std::string& scene : tuffeau_scenes) add(tuffeau_case(scene, reading), o);
      add(bentheim_case(reading), o);
    }
  if (suite == "paper")
    for (const StudyCase& c : paper_cases(o)) add(c, paper_tier_options(o));
  if (suite == "tradeoff")
    for (const std::vector<Setting>& settings : tradeoff_settings()) {  // the reference first, as the study makes them
      add(settings.back().study, tradeoff_options(o));
      for (std::size_t k = 0; k + 1 < settings.size(); ++k) add(settings[k].study, tradeoff_options(o));
    }
  return runs;
}

}  // namespace crushband::verification
