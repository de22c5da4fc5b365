// The scorecard (scorecard.hpp): each tolerance kind passes inside and at its bound and fails
// outside it, FEM counts only where it is given, and the files hold what was scored.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../scratch_dir.hpp"
#include "crushband/verification/scorecard.hpp"

using namespace crushband::verification;
namespace fs = std::filesystem;

namespace {

ScoreRow row_of(ToleranceKind kind, ScoreValue paper, ScoreValue sph, std::optional<ScoreValue> fem = std::nullopt) {
  return score({"quantity", {"4.2", "8"}, std::move(paper), std::move(sph), std::move(fem), kind, "1"});
}

// The cells of a CSV line (RFC 4180: a quoted cell may hold commas and doubled quotes).
std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char ch = line[k];
    if (quoted && ch == '"' && k + 1 < line.size() && line[k + 1] == '"') cells.back() += '"', ++k;
    else if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) cells.emplace_back();
    else cells.back() += ch;
  }
  return cells;
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

// For each kind: a value at its bound on either side passes (the paper's figures ± the issue's
// tolerance, as a reader would type them), one a little beyond fails.
TEST(Scorecard, EachToleranceKindPassesInsideAndAtItsBoundAndFailsOutside) {
  struct Case { ToleranceKind kind; double paper, low, high, beyond; };
  const std::vector<Case> cases{
      {ToleranceKind::band_width, 0.60, 0.51, 0.69, 0.695},  // ±15 % of 0.60 mm = ±0.09
      {ToleranceKind::angle, 53.3, 48.3, 58.3, 58.4},        // ±5°
      {ToleranceKind::onset_strain, 1.09, 0.89, 1.29, 1.3},  // ±0.2 % of γ_a
      {ToleranceKind::peak, 140.0, 126.0, 154.0, 154.1},     // ±10 % of 140 MPa = ±14
  };
  for (const Case& c : cases) {
    const std::string kind = tolerance_text(c.kind);
    EXPECT_TRUE(row_of(c.kind, c.paper, c.paper).pass) << kind;
    EXPECT_TRUE(row_of(c.kind, c.paper, c.low).pass) << kind << ": " << c.low;
    EXPECT_TRUE(row_of(c.kind, c.paper, c.high).pass) << kind << ": " << c.high;
    EXPECT_FALSE(row_of(c.kind, c.paper, c.beyond).pass) << kind << ": " << c.beyond;
    EXPECT_FALSE(row_of(c.kind, c.paper, 2.0 * c.paper - c.beyond).pass) << kind << ": " << 2.0 * c.paper - c.beyond;
  }
  EXPECT_TRUE(row_of(ToleranceKind::mode, "steep shear band", "steep shear band").pass);
  EXPECT_FALSE(row_of(ToleranceKind::mode, "steep shear band", "steep shear bands").pass);
  EXPECT_FALSE(row_of(ToleranceKind::angle, 53.3, NAN).pass);  // a failed measurement
  EXPECT_THROW(row_of(ToleranceKind::mode, "steep shear band", 1.0), std::invalid_argument);
  EXPECT_THROW(row_of(ToleranceKind::angle, 53.3, "53.3"), std::invalid_argument);
}

TEST(Scorecard, FemCountsWhereGivenAndIsAnEmptyCellWhereNot) {
  EXPECT_TRUE(row_of(ToleranceKind::angle, 53.3, 55.0).pass);  // on SPH alone
  EXPECT_TRUE(row_of(ToleranceKind::angle, 53.3, 55.0, 50.0).pass);
  EXPECT_FALSE(row_of(ToleranceKind::angle, 53.3, 55.0, 47.0).pass);  // FEM 6.3° off
  EXPECT_FALSE(row_of(ToleranceKind::angle, 53.3, 60.0, 53.3).pass);  // SPH 6.7° off
  const std::vector<ScoreRow> rows{
      score({"band angle to \"σ1\" [°]", {"4.2", "8"}, 53.3, 55.126, std::nullopt, ToleranceKind::angle, "1"}),
      score({"mode | σ_c = −2.5 MPa", {"4.3", "14"}, "shear-enhanced compaction band", "steep shear band",
             "shear-enhanced compaction band", ToleranceKind::mode, "2"})};
  const fs::path dir = crushband::testing::scratch_dir() / "scorecard";
  write_scorecard_csv(dir / "scorecard.csv", rows);
  write_scorecard_markdown(dir / "scorecard.md", rows);

  const auto csv = lines_of(dir / "scorecard.csv");
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv_cells(csv[0]),
            (std::vector<std::string>{"quantity", "source", "paper", "SPH", "FEM", "tolerance", "tier", "result"}));
  EXPECT_EQ(csv_cells(csv[1]), (std::vector<std::string>{"band angle to \"σ1\" [°]", "§4.2, Fig. 8", "53.3", "55.126",
                                                         "", "±5° (absolute)", "1", "pass"}));
  EXPECT_EQ(csv_cells(csv[2]),
            (std::vector<std::string>{"mode | σ_c = −2.5 MPa", "§4.3, Fig. 14", "shear-enhanced compaction band",
                                      "steep shear band", "shear-enhanced compaction band", "exact", "2", "fail"}));
  const auto md = lines_of(dir / "scorecard.md");
  ASSERT_EQ(md.size(), 4u);
  EXPECT_EQ(md[1], "| --- | --- | --- | --- | --- | --- | --- | --- |");
  EXPECT_EQ(md[2], "| band angle to \"σ1\" [°] | §4.2, Fig. 8 | 53.3 | 55.13 |  | ±5° (absolute) | 1 | pass |");
  EXPECT_EQ(md[3], "| mode \\| σ_c = −2.5 MPa | §4.3, Fig. 14 | shear-enhanced compaction band | steep shear band | "
                   "shear-enhanced compaction band | exact | 2 | fail |");
}

TEST(Scorecard, AQuantityTheRunDidNotShowFailsAndReadsNone) {
  const ScoreRow missing = row_of(ToleranceKind::onset_strain, 1.09, NAN);  // e.g. no band formed
  EXPECT_FALSE(missing.pass);
  const fs::path dir = crushband::testing::scratch_dir() / "scorecard_none";
  write_scorecard_csv(dir / "scorecard.csv", std::vector<ScoreRow>{missing});
  write_scorecard_markdown(dir / "scorecard.md", std::vector<ScoreRow>{missing});
  EXPECT_EQ(csv_cells(lines_of(dir / "scorecard.csv")[1])[3], "none");
  EXPECT_EQ(lines_of(dir / "scorecard.md")[2], "| quantity | §4.2, Fig. 8 | 1.09 | none |  | ±0.2 % of γ_a (absolute) | 1 | fail |");
}

// A row whose run was not made (verify paper --collect) is neither a pass nor a fail, even with a
// value inside the tolerance, and says so in both files.
TEST(Scorecard, ARowWhoseRunWasNotMadeReadsNotRun) {
  ScoreRow row{"quantity", {"4.2", "8"}, 53.3, std::string("not run"), std::nullopt, ToleranceKind::angle, "1"};
  row.made = false;
  const ScoreRow scored = score(row);
  EXPECT_FALSE(scored.pass);
  const fs::path dir = crushband::testing::scratch_dir() / "scorecard_not_run";
  write_scorecard_csv(dir / "scorecard.csv", std::vector<ScoreRow>{scored});
  write_scorecard_markdown(dir / "scorecard.md", std::vector<ScoreRow>{scored});
  EXPECT_EQ(csv_cells(lines_of(dir / "scorecard.csv")[1])[7], "not run");
  EXPECT_EQ(lines_of(dir / "scorecard.md")[2], "| quantity | §4.2, Fig. 8 | 53.3 | not run |  | ±5° (absolute) | 1 | not run |");
}
