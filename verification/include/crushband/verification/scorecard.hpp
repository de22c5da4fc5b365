#pragma once
// The scorecard of the comparison with the paper: one row per quantity with the paper's value,
// SPH's and, where there is one, FEM's, scored against a tolerance of its kind that is fixed here,
// before any run, so no run can move it:
//   band widths   ±15 % of the paper's value (relative)
//   angles        ±5° (absolute)
//   onset strains ±0.2 (absolute; strains in % of γ_a, so 0.2 percentage points)
//   peaks         ±10 % of the paper's value (relative)
//   modes         exact (the same text; map the paper's names with mode_category first)
// A value exactly at its tolerance passes (up to 1e-9 of the tolerance, so that the rounding of
// e.g. 0.6 · 1.15 cannot fail it). A row passes when SPH and, if present, FEM each pass.
//
//   const PaperFigures paper = load_paper(paper_figures_file(cases));
//   std::vector<ScoreRow> rows;
//   rows.push_back(score({"band angle to σ1 at σ_c = −150 MPa [°]", paper.berea_band_angles.source,
//                         paper.berea_band_angles.angle_to_sigma1_deg[0], sph_angle, std::nullopt,
//                         ToleranceKind::angle, "1"}));
//   rows.push_back(score({"mode at σ_c = −2.5 MPa", paper.tuffeau_modes.source,
//                         mode_category(paper.tuffeau_modes.mode[2]), sph_pattern.mode, fem_pattern.mode,
//                         ToleranceKind::mode, "1"}));
//   write_scorecard_markdown(dir / "scorecard.md", rows);
//   write_scorecard_csv(dir / "scorecard.csv", rows);
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <variant>

#include "crushband/verification/paper.hpp"

namespace crushband::verification {

// A number, or the text of a mode.
using ScoreValue = std::variant<double, std::string>;

enum class ToleranceKind { band_width, angle, onset_strain, peak, mode };

struct Tolerance {
  double bound = 0.0;     // 0 for modes: text equality
  bool relative = false;  // a fraction of |paper value| instead of an absolute difference
};
Tolerance tolerance_of(ToleranceKind kind);
std::string tolerance_text(ToleranceKind kind);  // e.g. "±15 % (relative)"

// `value` within the tolerance of `kind` of `paper`; throws std::invalid_argument when a mode is
// not two texts or a number not two numbers.
bool within_tolerance(ToleranceKind kind, const ScoreValue& paper, const ScoreValue& value);

struct ScoreRow {
  std::string quantity;  // with its unit; one line of text, as every text cell
  PaperSource source;    // the paper's section and figure
  ScoreValue paper, sph;
  std::optional<ScoreValue> fem;  // an empty cell when absent
  ToleranceKind kind = ToleranceKind::angle;
  std::string tier;
  bool made = true;   // false: its SPH run is not in the cache (`verify paper --collect`), so not scored
  bool pass = false;  // set by score
};

// The row with `pass` set: SPH within tolerance of the paper, and FEM too when the row has it;
// never for a row whose run was not made.
ScoreRow score(ScoreRow row);

// The rows as written (both files): quantity, source ("§4.2, Fig. 8"), paper, SPH, FEM,
// tolerance, tier, result ("pass"/"fail", "not run" for a row not made). A NaN value (not measured: no band, no onset) reads
// "none" and fails its row. Markdown numbers have 4 significant digits; CSV
// numbers the shortest text that reads back to the same double, and CSV cells with a comma or a
// quote are quoted (RFC 4180).
void write_scorecard_markdown(const std::filesystem::path& file, std::span<const ScoreRow> rows);
void write_scorecard_csv(const std::filesystem::path& file, std::span<const ScoreRow> rows);

}  // namespace crushband::verification
