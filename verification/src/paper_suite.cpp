// `crushband verify paper`: every scene of the paper the code has, scored against the paper's
// figures (cases/paper/figures.toml) in one scorecard, with a figure sheet per run, the growth of
// the band's width and the particle order in and outside the band (docs/outputs.md).
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "crushband/io/csv.hpp"
#include "crushband/io/gnuplot.hpp"
#include "crushband/io/hdf5.hpp"
#include "crushband/scene/scene.hpp"
#include "crushband/scene/point_case.hpp"
#include "crushband/verification/band_angles.hpp"
#include "crushband/verification/material_point_driver.hpp"
#include "crushband/verification/paper.hpp"
#include "crushband/verification/particle_order.hpp"
#include "crushband/verification/scorecard.hpp"
#include "crushband/verification/studies.hpp"
#include "crushband/verification/suite_text.hpp"
#include "crushband/verification/suites.hpp"

namespace crushband::verification {

namespace fs = std::filesystem;

namespace {

const StudyCase bentheim{"bentheim_notched", "bentheim_notched.toml", {}};
const StudyCase kernel_corrected{"bentheim_notched_kernel_correction", "bentheim_notched.toml",
                                 {"sph.kernel_correction=true"}};
const std::vector<std::string> berea_confinements = {"150", "200", "250"};  // −σ_c [MPa], the paper's order
const std::vector<std::string> tuffeau_scenes = {"1p0", "1p5", "2p5", "3p25", "4p0", "5p0", "6p0", "2p5_het1", "2p5_het3"};

StudyCase shipped(const std::string& stem) { return {stem, stem + ".toml", {}}; }

// The deal.II reference of the shipped scenes a row reads, at their [fem] mesh: Bentheim (the
// Δ = 0.5 mm width, the θ = 0.88 mode), Berea, and Tuffeau −2.5 MPa for its q minimum. The other
// Tuffeau rows read snapshots, which the FEM does not keep, so their runs (20 to 90 min of one
// core each) would feed no row. The quick tier keeps Bentheim and Berea, at 1 mm elements; none
// without o.fem.
std::vector<StudyCase> fem_cases(const SuiteOptions& o) {
  if (!o.fem) return {};
  std::vector<std::string> stems = {"bentheim_notched"};
  for (const std::string& c : berea_confinements) stems.push_back("berea_notched_" + c);
  if (o.tier != "quick") stems.push_back("tuffeau_2p5");
  std::vector<StudyCase> cases;
  for (const std::string& stem : stems)
    cases.push_back({stem + "_fem", stem + ".toml",
                     o.tier == "quick" ? std::vector<std::string>{"fem.element_size=1e-3"} : std::vector<std::string>{},
                     true});
  return cases;
}

std::vector<StudyCase> theta_cases(const PaperFigures& paper) {
  std::vector<StudyCase> cases;
  for (const double theta : paper.bentheim_grading_index.theta)
    cases.push_back(theta == 0.88 ? bentheim  // the shipped scene's θ
                                  : StudyCase{"grading_theta" + number(theta, 3), "bentheim_notched.toml",
                                              {"material.theta=" + number(theta, 6)}});
  return cases;
}

// The settings the tier and the options make the runs with, for every table.
std::string tier_text(const SuiteOptions& o) {
  const SuiteOptions t = paper_tier_options(o);
  std::string text = o.tier == "quick" ? "quick" : "full (the paper's settings)";
  if (t.speed_scale) text += "; SPH speed scale " + number(*t.speed_scale, 4);
  if (t.final_strain) text += "; platen travel to gamma_a = " + number(100.0 * *t.final_strain, 3) + " %";
  for (const std::string& s : t.overrides) text += "; " + s;
  return text;
}

// ---- the runs' data -------------------------------------------------------------------------

struct Particles {
  std::vector<double> x, y, plastic_strain, damage, density, kind;
};

struct Snapshot {
  double axial_strain = 0.0;
  Particles all;  // every particle, platen layers too
};

std::vector<std::string> snapshot_groups(const io::Hdf5File& h5) {
  std::vector<std::string> groups;
  for (const std::string& name : h5.children("/snapshots")) groups.push_back("/snapshots/" + name);
  return groups;
}

Snapshot read_snapshot(const io::Hdf5File& h5, const std::string& group) {
  Snapshot s;
  s.axial_strain = std::stod(h5.read_attribute(group, "axial_strain"));
  const std::vector<double> position = h5.read(group + "/position");
  for (std::size_t i = 0; 2 * i + 1 < position.size(); ++i) s.all.x.push_back(position[2 * i]), s.all.y.push_back(position[2 * i + 1]);
  s.all.plastic_strain = h5.read(group + "/eps_acc_p");
  s.all.damage = h5.read(group + "/damage");
  s.all.density = h5.read(group + "/density");
  s.all.kind = h5.read(group + "/kind");
  return s;
}

// The specimen's particles (kind 0) of a snapshot.
Particles specimen(const Particles& all) {
  Particles p;
  for (std::size_t i = 0; i < all.kind.size(); ++i) {
    if (all.kind[i] != 0.0) continue;
    p.x.push_back(all.x[i]), p.y.push_back(all.y[i]), p.plastic_strain.push_back(all.plastic_strain[i]);
    p.damage.push_back(all.damage[i]), p.density.push_back(all.density[i]), p.kind.push_back(0.0);
  }
  return p;
}

double spacing_of(const CaseResult& run) { return scene::load_scene(run.dir / "scene.toml").sph->spacing; }

}  // namespace

SuiteOptions paper_tier_options(const SuiteOptions& o) {
  SuiteOptions t = o;
  if (o.tier == "quick") {
    t.overrides.insert(t.overrides.begin(), "sph.C0=0.5");  // a --set of the user's comes later and wins
    if (!t.speed_scale) t.speed_scale = 2000.0;
  }
  return t;
}

std::vector<StudyCase> paper_cases(const SuiteOptions& o) {
  const PaperFigures paper = load_paper(paper_figures_file(o.cases));
  std::vector<StudyCase> all = resolution_cases(o);
  for (const auto& list : {length_scale_cases(o), theta_cases(paper), std::vector<StudyCase>{kernel_corrected}})
    all.insert(all.end(), list.begin(), list.end());
  for (const std::string& c : berea_confinements) all.push_back(shipped("berea_notched_" + c));
  for (const std::string& s : tuffeau_scenes) all.push_back(shipped("tuffeau_" + s));
  for (const StudyCase& c : fem_cases(o)) all.push_back(c);
  std::vector<StudyCase> unique;  // the shipped Bentheim scene serves the Δ, θ and order rows
  for (const StudyCase& c : all)
    if (std::none_of(unique.begin(), unique.end(), [&](const StudyCase& u) { return u.tag == c.tag; })) unique.push_back(c);
  return unique;
}

namespace {

using Results = std::map<std::string, CaseResult>;  // by tag

struct Card {
  std::vector<ScoreRow> rows;
  std::string tier;
  const Results* runs = nullptr;
  void add(std::string quantity, const PaperSource& source, ScoreValue paper, ScoreValue sph,
           std::optional<ScoreValue> fem, ToleranceKind kind, const std::string& made_by = "") {
    rows.push_back(score({std::move(quantity), source, std::move(paper), std::move(sph), std::move(fem), kind,
                          made_by.empty() ? tier : made_by}));
  }
  // A row measured on the SPH run `tag` (sph_of(run) its value), or, when the cache does not
  // hold that run (--collect), a row that says so and is not scored.
  template <class SphOf>
  void add_of(const std::string& tag, std::string quantity, const PaperSource& source, ScoreValue paper,
              SphOf sph_of, std::optional<ScoreValue> fem, ToleranceKind kind) {
    const auto it = runs->find(tag);
    if (it != runs->end()) return add(std::move(quantity), source, std::move(paper), sph_of(it->second), std::move(fem), kind);
    ScoreRow row{std::move(quantity), source, std::move(paper), std::string("not run"), std::move(fem), kind, tier};
    row.made = false;
    rows.push_back(score(std::move(row)));
  }
};

// The FEM run of a shipped scene, if the tier makes one.
const CaseResult* fem_of(const Results& runs, const std::string& stem) {
  const auto it = runs.find(stem + "_fem");
  return it == runs.end() ? nullptr : &it->second;
}

// The pattern at the end of a run of either solver: the SPH's specimen particles at Δ, or the
// FEM's cells (d at their centres, the element size as spacing).
BandPattern end_pattern(const CaseResult& r) {
  const EndField f = end_field_of_run(r.dir);
  return band_pattern(f.x, f.y, f.damage, f.spacing);
}
std::string end_mode(const CaseResult& r) { return end_pattern(r).mode; }

// A value of the FEM run, or an empty cell without one.
template <class Measure>
std::optional<ScoreValue> fem_value(const CaseResult* fem, Measure measure) {
  if (!fem) return std::nullopt;
  return ScoreValue(measure(*fem));
}

double mean_width_mm(const CaseResult& r) { return r.mean_width > 0.0 ? 1e3 * r.mean_width : NAN; }

void score_bentheim(Card& card, const PaperFigures& paper, const SuiteOptions& o) {
  const Results& runs = *card.runs;
  const auto& res = paper.bentheim_resolution;
  const std::vector<StudyCase> resolution = resolution_cases(o), length = length_scale_cases(o);
  // The FEM of the shipped scene fills the shipped scene's rows (Δ = 0.5 mm, θ = 0.88).
  const CaseResult* fem = fem_of(runs, bentheim.tag);
  const auto shipped_fem = [&](const StudyCase& c, auto measure) {
    return c.tag == bentheim.tag ? fem_value(fem, measure) : std::nullopt;
  };
  for (std::size_t k = 0; k < resolution.size(); ++k)
    card.add_of(resolution[k].tag,
                "Bentheim band width at delta = " + number(res.delta_mm[k], 3) + " mm, mean FWHM at x = -6/0/+6 mm [mm]",
                res.source, res.band_width_mm[k], mean_width_mm, shipped_fem(resolution[k], mean_width_mm),
                ToleranceKind::band_width);
  const auto& ls = paper.bentheim_length_scale;
  for (std::size_t k = 0; k < length.size(); ++k)
    card.add_of(length[k].tag, "Bentheim band width, gradient damage l = " + number(ls.l_over_delta[k], 3) + " delta [mm]",
                ls.source, ls.band_width_mm[k], mean_width_mm, std::nullopt, ToleranceKind::band_width);
  const auto& gi = paper.bentheim_grading_index;
  const std::vector<StudyCase> theta = theta_cases(paper);
  for (std::size_t k = 0; k < theta.size(); ++k) {
    card.add_of(theta[k].tag, "Bentheim mode at theta = " + number(gi.theta[k], 3), gi.source,
                mode_category(gi.pattern[k]), end_mode, shipped_fem(theta[k], end_mode), ToleranceKind::mode);
  }
}

std::string bands_text(const ConjugateBands& c) {
  if (c.conjugate) return "conjugate pair";
  if (c.bands.empty()) return "no band";
  return c.bands.size() == 1 ? "single band" : "two bands, not conjugate";
}

// The Berea readings of an end field: the band angle to σ1 (the mean of a conjugate pair), the
// bands, the neck.
struct BereaReading {
  double angle = NAN;
  std::string bands, neck;
};
BereaReading berea_reading(const CaseResult& run) {
  const EndField f = end_field_of_run(run.dir);
  const ConjugateBands c = conjugate_bands(f.x, f.y, f.damage, f.spacing);
  // Without a band the neck is not "intact" in the paper's sense (chevrons beside it): no reading.
  BereaReading r{c.bands.empty() ? NAN : std::abs(c.bands[0].angle_to_sigma1_deg), bands_text(c),
                 c.bands.empty() ? "no band" : c.neck_intact ? "intact" : "crushed"};
  if (c.conjugate) r.angle = 0.5 * (r.angle + std::abs(c.bands[1].angle_to_sigma1_deg));
  return r;
}

void score_berea(Card& card, const PaperFigures& paper) {
  const auto& b = paper.berea_band_angles;
  for (std::size_t k = 0; k < berea_confinements.size(); ++k) {
    const std::string stem = "berea_notched_" + berea_confinements[k];
    std::optional<BereaReading> sph, fem;  // each read once, for its three rows
    if (const auto it = card.runs->find(stem); it != card.runs->end()) sph = berea_reading(it->second);
    if (const CaseResult* f = fem_of(*card.runs, stem)) fem = berea_reading(*f);
    const auto of_fem = [&](auto field) { return fem ? std::optional<ScoreValue>((*fem).*field) : std::nullopt; };
    const auto of_sph = [&](auto field) { return [&sph, field](const CaseResult&) { return ScoreValue((*sph).*field); }; };
    const std::string at = " at sigma_c = " + number(b.confining_MPa[k], 4) + " MPa";
    card.add_of(stem, "Berea band angle to sigma_1" + at + " (mean of a conjugate pair) [deg]", b.source,
                b.angle_to_sigma1_deg[k], of_sph(&BereaReading::angle), of_fem(&BereaReading::angle), ToleranceKind::angle);
    card.add_of(stem, "Berea bands" + at, b.source, std::string("conjugate pair"), of_sph(&BereaReading::bands),
                of_fem(&BereaReading::bands), ToleranceKind::mode);
    card.add_of(stem, "Berea neck between the notches" + at, b.source, std::string("intact"), of_sph(&BereaReading::neck),
                of_fem(&BereaReading::neck), ToleranceKind::mode);
  }
}

// γ_a [%] of the smallest q_d after the peak.
double strain_of_minimum_after_peak(const CaseResult& r) {
  const auto t = io::read_csv(r.dir / "curve.csv");
  const auto& q = t.at("differential_stress");
  const auto& strain = t.at("axial_strain");
  const auto peak = std::max_element(q.begin(), q.end());
  const auto low = std::min_element(peak, q.end());
  return low == q.end() ? NAN : 100.0 * strain[std::size_t(low - q.begin())];
}

// The first snapshot of an SPH run, in order, whose specimen particles give a `read`ing (of the
// particles and Δ) that `holds`: that reading and the snapshot's γ_a, if any.
template <class Read, class Holds>
auto first_snapshot_reading(const fs::path& run_dir, Read read, Holds holds)
    -> std::optional<std::pair<decltype(read(Particles{}, 0.0)), double>> {
  const double spacing = scene::load_scene(run_dir / "scene.toml").sph->spacing;
  const io::Hdf5File h5(run_dir / "particles.h5", io::Hdf5File::Mode::read);
  for (const std::string& group : snapshot_groups(h5)) {
    const Snapshot s = read_snapshot(h5, group);
    auto reading = read(specimen(s.all), spacing);
    if (holds(reading)) return std::pair{std::move(reading), s.axial_strain};
  }
  return std::nullopt;
}

// The band pattern of the first snapshot of an SPH run that `holds`, if any.
template <class Holds>
std::optional<BandPattern> first_snapshot_pattern(const fs::path& run_dir, Holds holds) {
  const auto read = [](const Particles& p, double spacing) { return band_pattern(p.x, p.y, p.damage, spacing); };
  const auto found = first_snapshot_reading(run_dir, read, holds);
  return found ? std::optional<BandPattern>(found->first) : std::nullopt;
}

}  // namespace

std::optional<BandPattern> crossing_pattern(const fs::path& run_dir) {
  return first_snapshot_pattern(run_dir, [](const BandPattern& p) { return p.mode != "no band" && p.crosses_specimen; });
}

double second_band_strain(const fs::path& run_dir) {
  const auto read = [](const Particles& p, double spacing) { return conjugate_bands(p.x, p.y, p.damage, spacing); };
  const auto found = first_snapshot_reading(run_dir, read, [](const ConjugateBands& c) { return c.bands.size() == 2; });
  return found ? found->second : -1.0;
}

namespace {

// |β| of the fullest strip at the first snapshot with a band (band_pattern's "no band" below 0.5 % crushed).
double first_band_angle(const CaseResult& r) {
  const auto b = first_snapshot_pattern(r.dir, [](const BandPattern& p) { return p.mode != "no band"; });
  return b ? std::abs(b->angle_deg) : NAN;
}

std::string crossing_mode(const CaseResult& r) {
  const auto b = crossing_pattern(r.dir);
  return b ? b->mode : no_crossing_mode;
}
double crossing_angle(const CaseResult& r) {
  const auto b = crossing_pattern(r.dir);
  return b ? std::abs(b->angle_deg) : NAN;
}

double onset_pct(const CaseResult& r) {
  const double first = first_band_strain(r.dir / "curve.csv");
  return first < 0.0 ? NAN : 100.0 * first;
}
double second_band_pct(const CaseResult& r) {
  const double second = second_band_strain(r.dir);
  return second < 0.0 ? NAN : 100.0 * second;
}

void score_tuffeau(Card& card, const PaperFigures& paper) {
  const auto& m = paper.tuffeau_modes;
  for (std::size_t k = 0; k < m.confining_MPa.size(); ++k)
    card.add_of("tuffeau_" + tuffeau_scenes[k],
                "Tuffeau mode at sigma_c = " + number(m.confining_MPa[k], 3) + " MPa, when the band has crossed the specimen",
                m.source, mode_category(m.mode[k]), crossing_mode, std::nullopt, ToleranceKind::mode);
  // The FEM has no crushed fraction per output nor snapshots of its cells: no onset, no
  // first-snapshot or crossing reading.
  const CaseResult* low_fem = fem_of(*card.runs, "tuffeau_2p5");
  const std::string low = "tuffeau_2p5", high = "tuffeau_4p0";
  const auto& b2 = paper.tuffeau_bands_2p5;
  card.add_of(low, "Tuffeau -2.5 MPa: first band (1 % of particles crushed) at gamma_a [%]", b2.source,
              b2.first_band_pct, onset_pct, std::nullopt, ToleranceKind::onset_strain);
  card.add_of(low, "Tuffeau -2.5 MPa: band angle from the horizontal when it has crossed the specimen [deg]", b2.source,
              b2.band_angle_deg, crossing_angle, std::nullopt, ToleranceKind::angle);
  card.add_of(low, "Tuffeau -2.5 MPa: second band (two straight bands in a snapshot) at gamma_a [%]", b2.source,
              b2.second_band_pct, second_band_pct, std::nullopt, ToleranceKind::onset_strain);
  card.add_of(low, "Tuffeau -2.5 MPa: q minimum after the peak at gamma_a [%]", b2.source, b2.q_minimum_pct,
              strain_of_minimum_after_peak, fem_value(low_fem, strain_of_minimum_after_peak), ToleranceKind::onset_strain);
  const auto& b4 = paper.tuffeau_bands_4p0;
  card.add_of(high, "Tuffeau -4 MPa: first band (1 % of particles crushed) at gamma_a [%]", b4.source,
              b4.first_band_pct, onset_pct, std::nullopt, ToleranceKind::onset_strain);
  card.add_of(high, "Tuffeau -4 MPa: band angle from the horizontal at its first snapshot [deg]", b4.source,
              b4.band_angle_initial_deg, first_band_angle, std::nullopt, ToleranceKind::angle);
}

// The Tuffeau material point (cases/point/tuffeau_plane_strain.toml) along plane-strain compression
// at σ_c: |β| of the minimum of det A/det Aᵉ at its first plastic step, its first damage growth
// (the paper's "yielding": the particle crushes) and where d first reaches 0.5; NaN where the path
// never gets there. Before the first plastic step the point is elastic and the ratio is 1 at every β.
struct PointAngles {
  double plastic = NAN, crushing = NAN, crushed = NAN;
};
PointAngles tuffeau_point_angles(const SuiteOptions& o, double confining) {
  scene::PointCase c = scene::load_point_case(o.cases / "point" / "tuffeau_plane_strain.toml");
  c.path.confining = confining;
  PointAngles a;
  const auto first = [](double& slot, bool reached, double beta) { if (reached && std::isnan(slot)) slot = beta; };
  run_point_path(c, true, [&](const PointRecord& r) {
    const double beta = std::abs(r.min_beta) * 180.0 / M_PI;
    first(a.plastic, r.state.plastic, beta);
    first(a.crushing, r.state.damage_growing, beta);
    first(a.crushed, r.state.damage >= 0.5, beta);
  });
  return a;
}

void score_bifurcation(Card& card, const PaperFigures& paper, const SuiteOptions& o) {
  const auto& b = paper.tuffeau_bifurcation;
  const PointAngles low = tuffeau_point_angles(o, -2.5e6), high = tuffeau_point_angles(o, -4.0e6);
  const std::string point = "Tuffeau material point, beta of min det A/det Ae ", any = "material point (every tier)";
  card.add(point + "at -2.5 MPa before yield (first plastic step) [deg]", b.source, b.beta_2p5_before_yield_deg,
           low.plastic, std::nullopt, ToleranceKind::angle, any);
  card.add(point + "at -2.5 MPa at yield (first damage growth) [deg]", b.source, b.beta_2p5_at_yield_deg, low.crushing,
           std::nullopt, ToleranceKind::angle, any);
  card.add(point + "at -2.5 MPa later (d = 0.5) [deg]", b.source, b.beta_2p5_later_deg, low.crushed, std::nullopt,
           ToleranceKind::angle, any);
  card.add(point + "at -4 MPa before yield (first plastic step) [deg]", b.source, b.beta_4p0_before_yield_deg,
           high.plastic, std::nullopt, ToleranceKind::angle, any);
}

// ---- band growth, particle order, figure sheets ---------------------------------------------

// FWHM at x = −6/0/+6 mm of every snapshot from the band's first (0.5 % of the particles crushed)
// to the end; the number of rows.
std::size_t add_band_growth(io::CsvWriter& table, std::size_t index, const CaseResult& r, const std::string& settings) {
  const scene::Scene s = scene::load_scene(r.dir / "scene.toml");
  const std::vector<double> xs = {-6e-3, 0.0, 6e-3};
  const io::Hdf5File h5(r.dir / "particles.h5", io::Hdf5File::Mode::read);
  bool started = false;
  std::size_t rows = 0;
  for (const std::string& group : snapshot_groups(h5)) {
    const Snapshot snap = read_snapshot(h5, group);
    const Particles p = specimen(snap.all);
    if (!(started = started || crushed_fraction(p.damage) >= no_band_below_crushed_fraction)) continue;
    const auto sections = band_widths_of_particles(p.x, p.y, p.plastic_strain, s.sph->kh * s.sph->spacing,
                                                   s.sph->spacing, s.geometry.height, xs);
    std::vector<std::string> row = {std::to_string(index), r.study.tag, number(100.0 * snap.axial_strain, 6),
                                    number(crushed_fraction(p.damage), 4)};
    double sum = 0.0;
    int found = 0;
    for (const BandSection& b : sections) {
      row.push_back(b.fit.found ? number(1e3 * b.fit.fwhm, 5) : "");
      if (b.fit.found) sum += b.fit.fwhm, ++found;
    }
    row.push_back(found ? number(1e3 * sum / found, 5) : "");
    row.push_back(settings);
    table.row(row);
    ++rows;
  }
  return rows;
}

std::vector<fs::path> write_band_growth(const fs::path& dir, const std::vector<const CaseResult*>& runs,
                                        const std::string& settings, bool figures) {
  const fs::path csv = dir / "band_growth.csv";
  std::size_t rows = 0;
  {
    io::CsvWriter t(csv, {"run_index", "run", "axial_strain_pct", "crushed_fraction", "fwhm_x-6_mm", "fwhm_x0_mm",
                          "fwhm_x+6_mm", "mean_fwhm_mm", "settings"});
    for (std::size_t k = 0; k < runs.size(); ++k) rows += add_band_growth(t, k, *runs[k], settings);
  }
  if (!figures || rows == 0) return {csv};  // no run has a band yet: nothing to draw
  io::Panel panel{"band width as the band grows (mean FWHM of ε^p_{acc} at x = −6, 0, +6 mm)", "axial strain γ_a [%]",
                  "FWHM [mm]", "", {}};
  for (std::size_t k = 0; k < runs.size(); ++k)
    panel.series.push_back(io::rows_where({csv, "axial_strain_pct", "mean_fwhm_mm", io::plain_text(runs[k]->study.tag)},
                                          "run_index", double(k)));
  io::write_figure(dir / "band_growth.png", {panel});
  return {csv, dir / "band_growth.png"};
}

// The order at the end of the run of its specimen's interior particles (≥ 2h from the free sides
// beside the notch tips and from the platens), in the band (d ≥ 0.5) and outside it. Volumes are
// m/ρ with the lattice's mass ρ_0Δ² (the first snapshot's ρ).
void add_particle_order(io::CsvWriter& table, const CaseResult& r, const std::string& settings) {
  const scene::Scene s = scene::load_scene(r.dir / "scene.toml");
  const double delta = s.sph->spacing, h = s.sph->kh * delta;
  const io::Hdf5File h5(r.dir / "particles.h5", io::Hdf5File::Mode::read);
  const std::vector<std::string> groups = snapshot_groups(h5);
  const Snapshot first = read_snapshot(h5, groups.front()), last = read_snapshot(h5, groups.back());
  const Particles& p = last.all;
  std::vector<double> volume(p.x.size());
  for (std::size_t j = 0; j < volume.size(); ++j) volume[j] = first.all.density[j] * delta * delta / p.density[j];
  const double reach = 0.5 * s.geometry.width - (s.geometry.notch ? s.geometry.notch->depth : 0.0) - 2.0 * h;
  const double top = s.geometry.height * (1.0 - last.axial_strain) - 2.0 * h;
  std::vector<std::size_t> band, outside;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (p.kind[i] == 0.0 && std::abs(p.x[i]) <= reach && p.y[i] >= 2.0 * h && p.y[i] <= top)
      (p.damage[i] >= 0.5 ? band : outside).push_back(i);
  for (const auto& [region, at] : {std::pair{"band (d >= 0.5)", &band}, std::pair{"outside the band", &outside}}) {
    const OrderSummary o = summarise(kernel_sums(p.x, p.y, volume, h, *at));
    const auto cell = [&](double v) { return o.particles ? number(v, 4) : std::string(); };  // empty: no particle
    table.row({r.study.tag, s.sph->kernel_correction ? "true" : "false", region, std::to_string(o.particles),
               cell(o.mean_gradient), cell(o.max_gradient), cell(o.mean_shepard_error), cell(o.max_shepard_error),
               number(100.0 * last.axial_strain, 4), settings});
  }
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  const auto above = std::lower_bound(x.begin(), x.end(), at);
  if (above == x.begin()) return y.front();
  if (above == x.end()) return y.back();
  const std::size_t k = std::size_t(above - x.begin());
  return y[k - 1] + (y[k] - y[k - 1]) * (at - x[k - 1]) / (x[k] - x[k - 1]);
}

// The paper's marked strains of a run [%]: the onsets and the q minimum its text names.
std::vector<double> marked_strains_pct(const std::string& tag, const PaperFigures& paper) {
  if (tag == "tuffeau_2p5")
    return {paper.tuffeau_bands_2p5.first_band_pct, paper.tuffeau_bands_2p5.second_band_pct, paper.tuffeau_bands_2p5.q_minimum_pct};
  if (tag == "tuffeau_4p0") return {paper.tuffeau_bands_4p0.first_band_pct};
  return {};
}

// The snapshots nearest to the strains [%], in order, each once.
std::vector<std::string> nearest_snapshots(const io::Hdf5File& h5, const std::vector<double>& strains_pct) {
  std::vector<std::pair<double, std::string>> all;
  for (const std::string& g : snapshot_groups(h5)) all.push_back({100.0 * std::stod(h5.read_attribute(g, "axial_strain")), g});
  std::vector<std::pair<double, std::string>> picked;
  for (const double target : strains_pct) {
    const auto best = std::min_element(all.begin(), all.end(), [&](const auto& a, const auto& b) {
      return std::abs(a.first - target) < std::abs(b.first - target);
    });
    if (std::find(picked.begin(), picked.end(), *best) == picked.end()) picked.push_back(*best);
  }
  std::sort(picked.begin(), picked.end());
  std::vector<std::string> groups;
  for (const auto& p : picked) groups.push_back(p.second);
  return groups;
}

// sheets/<run>/: ε^p_acc and d at the paper's marked strains, the SPH's first band and the end
// (eps_acc_p.png, damage.png), and the force curve with those strains marked (curve.png).
fs::path write_sheet(const fs::path& dir, const CaseResult& r, const PaperFigures& paper) {
  const fs::path sheet = dir / "sheets" / r.study.tag;
  fs::create_directories(sheet);
  const double spacing = spacing_of(r);
  const auto curve = io::read_csv(r.dir / "curve.csv");
  std::vector<double> strains = marked_strains_pct(r.study.tag, paper);
  const std::size_t paper_marks = strains.size();
  if (const double onset = onset_pct(r); std::isfinite(onset)) strains.push_back(onset);
  strains.push_back(100.0 * curve.at("axial_strain").back());
  const io::Hdf5File h5(r.dir / "particles.h5", io::Hdf5File::Mode::read);
  io::MapFigure plastic{io::plain_text(r.study.tag) + ": ε^p_{acc}", {}, true}, damage{io::plain_text(r.study.tag) + ": d", {}, true};
  plastic.width = damage.width = 1500, plastic.height = damage.height = 680;
  for (const std::string& group : nearest_snapshots(h5, strains)) {
    const Snapshot snap = read_snapshot(h5, group);
    const Particles p = specimen(snap.all);
    const fs::path csv = sheet / ("snapshot_" + number(100.0 * snap.axial_strain, 4) + "pct.csv");
    {
      io::CsvWriter t(csv, {"x", "y", "eps_acc_p", "damage"});
      for (std::size_t i = 0; i < p.x.size(); ++i) t.row({p.x[i], p.y[i], p.plastic_strain[i], p.damage[i]});
    }
    const std::string title = "γ_a = " + number(100.0 * snap.axial_strain, 3) + " %";
    plastic.panels.push_back({{csv, "x", "y", spacing}, title, "eps_acc_p", 1.0, 0.0, {}});
    damage.panels.push_back({{csv, "x", "y", spacing}, title, "damage", 1.0, 0.0, 1.0});
  }
  io::write_maps(sheet / "eps_acc_p.png", plastic);
  io::write_maps(sheet / "damage.png", damage);
  {
    io::CsvWriter marks(sheet / "marks.csv", {"axial_strain", "differential_stress", "paper"});
    for (std::size_t k = 0; k < strains.size(); ++k)
      // A mark beyond the run's travel has no point; the end's own mark went through 100·γ/100, so
      // a rounding above γ_end keeps it.
      if (1e-2 * strains[k] <= curve.at("axial_strain").back() * (1.0 + 1e-12))
        marks.row({1e-2 * strains[k], interpolate(curve.at("axial_strain"), curve.at("differential_stress"), 1e-2 * strains[k]),
                   k < paper_marks ? 1.0 : 0.0});
  }
  const fs::path c = r.dir / "curve.csv", m = sheet / "marks.csv";
  io::write_figure(sheet / "curve.png",
                   {{io::plain_text(r.study.tag) + ": differential stress", "axial strain γ_a [%]", "q_d [MPa]", "",
                     {{c, "axial_strain", "differential_stress", "SPH", 100.0, 1e-6},
                      io::rows_where({m, "axial_strain", "differential_stress", "the paper's marked strains", 100.0, 1e-6}, "paper", 1.0),
                      io::rows_where({m, "axial_strain", "differential_stress", "the snapshots' other strains", 100.0, 1e-6}, "paper", 0.0)}}});
  return sheet;
}

std::vector<const CaseResult*> band_growth_runs(const Results& runs, const PaperFigures& paper, const SuiteOptions& o) {
  std::vector<std::string> tags = {bentheim.tag};
  const std::vector<StudyCase> length = length_scale_cases(o);
  for (std::size_t k = 0; k < length.size(); ++k)
    if (paper.bentheim_length_scale.l_over_delta[k] == 0.5 || paper.bentheim_length_scale.l_over_delta[k] == 1.0)
      tags.push_back(length[k].tag);
  for (const std::string& c : berea_confinements) tags.push_back("berea_notched_" + c);
  std::vector<const CaseResult*> out;  // those the cache holds (all but with --collect)
  for (const std::string& tag : tags)
    if (const auto it = runs.find(tag); it != runs.end()) out.push_back(&it->second);
  return out;
}

std::vector<std::string> scorecard_lines(const std::vector<ScoreRow>& rows) {
  const auto passed = std::count_if(rows.begin(), rows.end(), [](const ScoreRow& r) { return r.pass; });
  const auto made = std::count_if(rows.begin(), rows.end(), [](const ScoreRow& r) { return r.made; });
  std::vector<std::string> lines = {"scorecard: " + std::to_string(rows.size()) + " rows, " + std::to_string(passed) +
                                    " pass, " + std::to_string(made - passed) + " fail"};
  if (made < std::ptrdiff_t(rows.size())) lines[0] += ", " + std::to_string(rows.size() - std::size_t(made)) + " not run";
  const auto text = [](const ScoreValue& v) {
    return std::holds_alternative<double>(v) ? number(std::get<double>(v), 4) : std::get<std::string>(v);
  };
  const auto value = [&](const ScoreValue& v) { return text(v).empty() ? std::string("none") : text(v); };
  for (const ScoreRow& r : rows)
    if (r.made && !r.pass)
      lines.push_back("fail: " + r.quantity + ": paper " + text(r.paper) + ", SPH " + value(r.sph) +
                      (r.fem ? ", FEM " + value(*r.fem) : std::string()));
  return lines;
}

// σ_c of a scene stem's suffix, "3p25" → −3.25 MPa.
double confining_of(const std::string& suffix) {
  std::string text = suffix;
  std::replace(text.begin(), text.end(), 'p', '.');
  return -std::stod(text);
}

// The figures' lists are scored against the shipped scenes in order: the same confinements.
void require_figures_match_scenes(const PaperFigures& paper, const fs::path& file) {
  const auto require = [&](const std::vector<double>& listed, const std::vector<std::string>& stems, const std::string& key) {
    bool same = listed.size() == stems.size();
    for (std::size_t k = 0; same && k < stems.size(); ++k) same = std::abs(listed[k] - confining_of(stems[k])) < 1e-9;
    if (!same)
      throw scene::InputError(file.string() + ": " + key + " must list the confinements of the shipped scenes, " +
                              std::to_string(stems.size()) + " values in MPa from " + number(confining_of(stems.front()), 4));
  };
  require(paper.berea_band_angles.confining_MPa, berea_confinements, "[berea.band_angles] confining_MPa");
  require(paper.tuffeau_modes.confining_MPa, {tuffeau_scenes.begin(), tuffeau_scenes.begin() + 7},
          "[tuffeau.modes] confining_MPa");
}

}  // namespace

SuiteReport paper_suite(const SuiteOptions& options) {
  const SuiteOptions o = paper_tier_options(options);
  const fs::path dir = o.out / "paper";
  const PaperFigures paper = load_paper(paper_figures_file(o.cases));
  require_figures_match_scenes(paper, paper_figures_file(o.cases));
  Results runs;
  std::vector<std::string> not_run;  // --collect: the runs the cache does not hold finished
  for (const StudyCase& c : paper_cases(o)) {
    std::optional<CaseResult> r = o.collect ? finished_case(c, o) : run_case(c, o);
    if (r) runs.emplace(c.tag, std::move(*r));
    else not_run.push_back(c.tag);
  }
  Card card{{}, tier_text(options), &runs};
  score_bentheim(card, paper, o);
  score_berea(card, paper);
  score_tuffeau(card, paper);
  score_bifurcation(card, paper, o);
  SuiteReport r;
  write_scorecard_markdown(dir / "scorecard.md", card.rows);
  write_scorecard_csv(dir / "scorecard.csv", card.rows);
  r.files = {dir / "scorecard.md", dir / "scorecard.csv", dir / "particle_order.csv"};
  {
    io::CsvWriter order(dir / "particle_order.csv", {"run", "kernel_correction", "region", "particles", "mean_grad_unity_h",
                                                     "max_grad_unity_h", "mean_shepard_error", "max_shepard_error",
                                                     "axial_strain_pct", "settings"});
    for (const StudyCase* c : {&bentheim, &kernel_corrected})
      if (const auto it = runs.find(c->tag); it != runs.end()) add_particle_order(order, it->second, card.tier);
  }
  for (const fs::path& f : write_band_growth(dir, band_growth_runs(runs, paper, o), card.tier, o.figures)) r.files.push_back(f);
  if (o.figures)
    for (const auto& [tag, run] : runs)
      if (!run.study.fem) r.files.push_back(write_sheet(dir, run, paper));
  r.lines = scorecard_lines(card.rows);
  r.lines.push_back(!o.fem                   ? "FEM column: empty, the FEM runs were left out (--no-fem)"
                    : options.tier == "quick" ? "FEM column: the deal.II reference of the Bentheim and Berea scenes at 1 mm elements"
                                              : "FEM column: the deal.II reference of the Bentheim, Berea and Tuffeau -2.5 MPa scenes at their [fem] mesh");
  r.lines.push_back("not scored: the heterogeneous runs (the paper gives no number; see their sheets)");
  if (!not_run.empty()) {
    std::string line = "not run (--collect: not in the cache finished):";
    for (const std::string& tag : not_run) line += " " + tag;
    r.lines.push_back(line);
  }
  r.lines.push_back("tier " + card.tier);
  return r;
}

}  // namespace crushband::verification
