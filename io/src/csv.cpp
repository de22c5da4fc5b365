#include "crushband/io/csv.hpp"

#include "crushband/io/errors.hpp"
#include "crushband/io/text_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace crushband::io {

CsvWriter::CsvWriter(const std::filesystem::path& file, std::vector<std::string> columns)
    : columns_(columns.size()), file_(file) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  out_ = std::fopen(file.string().c_str(), "w");
  if (!out_) throw WriteError(file.string() + ": cannot write: " + std::strerror(errno));
  for (std::size_t i = 0; i < columns.size(); ++i) std::fprintf(out_, i ? ",%s" : "%s", columns[i].c_str());
  std::fputc('\n', out_);
  flush();
}

namespace {

// The numbers of one CSV row, or nothing when a cell is not a finite number or the count is wrong.
std::optional<std::vector<double>> numeric_row(const std::string& line, std::size_t columns) {
  std::vector<double> values;
  std::stringstream cells(line);
  for (std::string cell; std::getline(cells, cell, ',');) {
    char* end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
    values.push_back(v);
  }
  if (values.size() != columns) return std::nullopt;
  return values;
}

std::string file_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

CsvWriter::CsvWriter(const std::filesystem::path& file, std::vector<std::string> columns, double keep_through)
    : columns_(columns.size()), file_(file) {
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  const std::string text = file_text(file);
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != header)
    throw FormatError(file.string() + ": cannot continue: missing, or not a file of columns " + header);
  // Only whole rows count: a last line without its newline was cut by a crash and is dropped.
  const std::size_t whole = text.back() == '\n' ? text.size() : text.rfind('\n') + 1;
  std::ostringstream kept;
  kept << header << '\n';
  double last = -INFINITY;
  for (long row = 2; in.tellg() >= 0 && std::size_t(in.tellg()) < whole && std::getline(in, line); ++row) {
    const auto values = numeric_row(line, columns_);
    if (!values || values->front() <= last)
      throw FormatError(file.string() + ": row " + std::to_string(row) + " is damaged (not " +
                        std::to_string(columns_) + " finite numbers with an increasing first column)");
    if (values->front() > keep_through) break;
    last = values->front();
    kept << line << '\n';
  }
  if (last != keep_through)
    throw FormatError(file.string() + ": has no row at " + std::to_string(long(keep_through)) +
                      ", where the checkpoint is (rows end at " + std::to_string(long(last)) +
                      "): it was cut or replaced, so the run cannot be continued");
  // The kept rows replace the file whole (a temporary file renamed over it), so a kill here leaves
  // either curve, never a truncated one that no resume can continue.
  write_text_file(file, kept.str());
  out_ = std::fopen(file.string().c_str(), "a");
  if (!out_) throw WriteError(file.string() + ": cannot write: " + std::strerror(errno));
}

CsvWriter::~CsvWriter() {
  if (out_) std::fclose(out_);
}

void CsvWriter::row(std::span<const double> values) {
  if (values.size() != columns_)
    throw std::logic_error(file_.string() + ": row of " + std::to_string(values.size()) + " values for " +
                           std::to_string(columns_) + " columns");
  for (std::size_t i = 0; i < values.size(); ++i) std::fprintf(out_, i ? ",%.17g" : "%.17g", values[i]);
  std::fputc('\n', out_);
  flush();
}

void CsvWriter::row(const std::vector<std::string>& cells) {
  if (cells.size() != columns_)
    throw std::logic_error(file_.string() + ": row of " + std::to_string(cells.size()) + " cells for " +
                           std::to_string(columns_) + " columns");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const bool quote = cells[i].find_first_of(",\"") != std::string::npos;
    std::string cell = quote ? "\"" : "";  // RFC 4180: quoted, with each quote doubled
    for (const char c : cells[i]) cell += quote && c == '"' ? std::string(2, c) : std::string(1, c);
    if (quote) cell += '"';
    std::fprintf(out_, i ? ",%s" : "%s", cell.c_str());
  }
  std::fputc('\n', out_);
  flush();
}

void CsvWriter::flush() {
  // A full disk shows here: stdio keeps the error until the buffer is written.
  if (std::fflush(out_) != 0 || std::ferror(out_))
    throw WriteError(file_.string() + ": cannot write: " + std::strerror(errno));
}

std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line, cell;
  if (!std::getline(in, line)) throw FormatError(file.string() + ": cannot read a CSV header");
  std::vector<std::string> names;
  for (std::stringstream header(line); std::getline(header, cell, ',');) names.push_back(cell);
  std::map<std::string, std::vector<double>> columns;
  for (long row = 2; std::getline(in, line); ++row) {
    std::stringstream values(line);
    for (const std::string& name : names) {
      if (!std::getline(values, cell, ','))
        throw FormatError(file.string() + ": row " + std::to_string(row) + " has too few values");
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || !std::isfinite(v))
        throw FormatError(file.string() + ": row " + std::to_string(row) + ", column " + name + ": '" + cell +
                          "' is not a finite number");
      columns[name].push_back(v);
    }
  }
  return columns;
}

}  // namespace crushband::io
