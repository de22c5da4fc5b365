#include "crushband/verification/scorecard.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "crushband/io/csv.hpp"
#include "crushband/io/errors.hpp"

namespace crushband::verification {

namespace {

const std::vector<std::string> scorecard_columns{"quantity", "source", "paper", "SPH",   "FEM",
                                                 "tolerance", "tier",  "result"};

std::string source_text(const PaperSource& s) { return "§" + s.section + ", Fig. " + s.figure; }

// A number with `digits` significant digits, or the shortest text that reads back to it (digits = 0);
// "none" for NaN, a quantity the run did not show (no band, no onset).
std::string value_text(const ScoreValue& v, int digits) {
  if (const auto* text = std::get_if<std::string>(&v)) return *text;
  const double x = std::get<double>(v);
  if (std::isnan(x)) return "none";
  char buffer[64];
  if (digits > 0) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
    return buffer;
  }
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, x).ptr);
}

std::vector<std::string> row_cells(const ScoreRow& r, int digits) {
  return {r.quantity, source_text(r.source), value_text(r.paper, digits), value_text(r.sph, digits),
          r.fem ? value_text(*r.fem, digits) : "", tolerance_text(r.kind), r.tier, !r.made ? "not run" : r.pass ? "pass" : "fail"};
}

// A markdown table cell: a '|' would end it.
std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char ch : text) ch == '|' ? out += "\\|" : out += ch;
  return out;
}

void markdown_line(std::ostream& out, const std::vector<std::string>& cells) {
  for (const std::string& cell : cells) out << "| " << markdown_cell(cell) << ' ';
  out << "|\n";
}

}  // namespace

Tolerance tolerance_of(ToleranceKind kind) {
  switch (kind) {
    case ToleranceKind::band_width: return {0.15, true};
    case ToleranceKind::angle: return {5.0, false};
    case ToleranceKind::onset_strain: return {0.2, false};
    case ToleranceKind::peak: return {0.10, true};
    case ToleranceKind::mode: return {0.0, false};
  }
  throw std::invalid_argument("tolerance_of: unknown kind");
}

std::string tolerance_text(ToleranceKind kind) {
  switch (kind) {
    case ToleranceKind::band_width: return "±15 % (relative)";
    case ToleranceKind::angle: return "±5° (absolute)";
    case ToleranceKind::onset_strain: return "±0.2 % of γ_a (absolute)";
    case ToleranceKind::peak: return "±10 % (relative)";
    case ToleranceKind::mode: return "exact";
  }
  throw std::invalid_argument("tolerance_text: unknown kind");
}

bool within_tolerance(ToleranceKind kind, const ScoreValue& paper, const ScoreValue& value) {
  const bool texts = std::holds_alternative<std::string>(paper) && std::holds_alternative<std::string>(value);
  const bool numbers = std::holds_alternative<double>(paper) && std::holds_alternative<double>(value);
  if (kind == ToleranceKind::mode ? !texts : !numbers)
    throw std::invalid_argument(kind == ToleranceKind::mode ? "a mode is scored on two texts"
                                                            : "a " + tolerance_text(kind) + " row needs two numbers");
  if (texts) return std::get<std::string>(paper) == std::get<std::string>(value);
  const Tolerance t = tolerance_of(kind);
  const double p = std::get<double>(paper), v = std::get<double>(value);
  const double allowed = t.bound * (t.relative ? std::abs(p) : 1.0);
  return std::abs(v - p) <= allowed * (1.0 + 1e-9);  // NaN fails
}

ScoreRow score(ScoreRow row) {
  if (!row.made) return row.pass = false, row;
  try {
    row.pass = within_tolerance(row.kind, row.paper, row.sph) &&
               (!row.fem || within_tolerance(row.kind, row.paper, *row.fem));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("scorecard row '" + row.quantity + "': " + e.what());
  }
  return row;
}

void write_scorecard_markdown(const std::filesystem::path& file, std::span<const ScoreRow> rows) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  markdown_line(out, scorecard_columns);
  markdown_line(out, std::vector<std::string>(scorecard_columns.size(), "---"));
  for (const ScoreRow& r : rows) markdown_line(out, row_cells(r, 4));
  if (!out.flush()) throw io::WriteError(file.string() + ": cannot write");
}

void write_scorecard_csv(const std::filesystem::path& file, std::span<const ScoreRow> rows) {
  io::CsvWriter out(file, scorecard_columns);
  for (const ScoreRow& r : rows) out.row(row_cells(r, 0));
}

}  // namespace crushband::verification
