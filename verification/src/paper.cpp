#include "crushband/verification/paper.hpp"


#include "crushband/scene/input.hpp"

namespace crushband::verification {

using scene::Range;
using scene::TableReader;

namespace {

PaperSource source_of(TableReader& t) { return {t.string("section"), t.string("figure")}; }

// Arrays that tabulate one study column by column must have one entry per row.
void same_length(const TableReader& t, std::string_view key, std::size_t n, std::size_t rows) {
  if (n != rows) t.fail(key, "an array of " + std::to_string(n), "must have " + std::to_string(rows) + " entries, one per row");
}

const Range angle = Range::closed(-90.0, 90.0);
const Range strain_pct = Range::open(0.0, 100.0);

void read_bentheim(TableReader bentheim, PaperFigures& f) {
  TableReader res = bentheim.table("resolution");
  auto& r = f.bentheim_resolution;
  r = {source_of(res), res.numbers("delta_mm", Range::positive()), res.numbers("k_h", Range::positive()),
       res.numbers("particles", Range::positive()), res.numbers("band_width_mm", Range::positive())};
  same_length(res, "k_h", r.k_h.size(), r.delta_mm.size());
  same_length(res, "particles", r.particles.size(), r.delta_mm.size());
  same_length(res, "band_width_mm", r.band_width_mm.size(), r.delta_mm.size());
  res.finish();
  TableReader len = bentheim.table("length_scale");
  auto& l = f.bentheim_length_scale;
  l = {source_of(len), len.numbers("l_over_delta", Range::positive()), len.numbers("band_width_mm", Range::positive())};
  same_length(len, "band_width_mm", l.band_width_mm.size(), l.l_over_delta.size());
  len.finish();
  TableReader grading = bentheim.table("grading_index");
  auto& g = f.bentheim_grading_index;
  g = {source_of(grading), grading.numbers("theta", Range::closed(0.0, 1.0)), grading.strings("pattern")};
  same_length(grading, "pattern", g.pattern.size(), g.theta.size());
  grading.finish();
  bentheim.finish();
}

void read_berea(TableReader berea, PaperFigures& f) {
  TableReader t = berea.table("band_angles");
  auto& b = f.berea_band_angles;
  b = {source_of(t), t.numbers("confining_MPa", Range::negative()), t.numbers("angle_to_sigma1_deg", angle),
       t.number("experiment_mean_angle_to_sigma1_deg", angle)};
  same_length(t, "angle_to_sigma1_deg", b.angle_to_sigma1_deg.size(), b.confining_MPa.size());
  t.finish();
  berea.finish();
}

void read_tuffeau(TableReader tuffeau, PaperFigures& f) {
  TableReader bif = tuffeau.table("bifurcation");
  f.tuffeau_bifurcation = {source_of(bif), bif.number("beta_2p5_before_yield_deg", angle),
                           bif.number("beta_2p5_at_yield_deg", angle), bif.number("beta_2p5_later_deg", angle),
                           bif.number("beta_4p0_before_yield_deg", angle)};
  bif.finish();
  TableReader b25 = tuffeau.table("bands_2p5");
  f.tuffeau_bands_2p5 = {source_of(b25), b25.number("band_angle_deg", angle), b25.number("first_band_pct", strain_pct),
                         b25.number("second_band_pct", strain_pct), b25.number("q_minimum_pct", strain_pct)};
  b25.finish();
  TableReader b40 = tuffeau.table("bands_4p0");
  f.tuffeau_bands_4p0 = {source_of(b40), b40.number("first_band_pct", strain_pct),
                         b40.number("band_angle_initial_deg", angle)};
  b40.finish();
  TableReader modes = tuffeau.table("modes");
  auto& m = f.tuffeau_modes;
  m = {source_of(modes), modes.numbers("confining_MPa", Range::negative()), modes.strings("mode")};
  same_length(modes, "mode", m.mode.size(), m.confining_MPa.size());
  modes.finish();
  tuffeau.finish();
}

}  // namespace

PaperFigures load_paper(const std::filesystem::path& file) {
  const toml::table root = scene::parse_file(file);
  TableReader top(&root, file, "");
  PaperFigures f;
  read_bentheim(top.table("bentheim"), f);
  read_berea(top.table("berea"), f);
  read_tuffeau(top.table("tuffeau"), f);
  top.finish();
  return f;
}

}  // namespace crushband::verification
