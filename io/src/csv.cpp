#include "crushband/io/csv.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace crushband::io {

CsvWriter::CsvWriter(const std::filesystem::path& file, std::vector<std::string> columns)
    : columns_(columns.size()), file_(file) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  out_ = std::fopen(file.string().c_str(), "w");
  if (!out_) throw std::runtime_error(file.string() + ": cannot write: " + std::strerror(errno));
  for (std::size_t i = 0; i < columns.size(); ++i) std::fprintf(out_, i ? ",%s" : "%s", columns[i].c_str());
  std::fputc('\n', out_);
  std::fflush(out_);
}

CsvWriter::CsvWriter(const std::filesystem::path& file, std::vector<std::string> columns, double keep_through)
    : columns_(columns.size()), file_(file) {
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line) || line != header)
    throw std::runtime_error(file.string() + ": cannot continue: missing, or not a file of columns " + header);
  std::ostringstream kept;
  kept << header << '\n';
  while (std::getline(in, line))
    if (!line.empty() && std::stod(line.substr(0, line.find(','))) <= keep_through) kept << line << '\n';
  in.close();
  out_ = std::fopen(file.string().c_str(), "w");
  if (!out_) throw std::runtime_error(file.string() + ": cannot write: " + std::strerror(errno));
  std::fputs(kept.str().c_str(), out_);
  std::fflush(out_);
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
  std::fflush(out_);
}

void CsvWriter::row(const std::vector<std::string>& cells) {
  if (cells.size() != columns_)
    throw std::logic_error(file_.string() + ": row of " + std::to_string(cells.size()) + " cells for " +
                           std::to_string(columns_) + " columns");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const bool quote = cells[i].find_first_of(",\"") != std::string::npos;
    std::string cell = cells[i];
    if (quote) {
      for (std::size_t k = 0; (k = cell.find('"', k)) != std::string::npos; k += 2) cell.insert(k, "\"");
      cell = "\"" + cell + "\"";
    }
    std::fprintf(out_, i ? ",%s" : "%s", cell.c_str());
  }
  std::fputc('\n', out_);
  std::fflush(out_);
}

std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line, cell;
  if (!std::getline(in, line)) throw std::runtime_error(file.string() + ": cannot read a CSV header");
  std::vector<std::string> names;
  for (std::stringstream header(line); std::getline(header, cell, ',');) names.push_back(cell);
  std::map<std::string, std::vector<double>> columns;
  for (long row = 2; std::getline(in, line); ++row) {
    std::stringstream values(line);
    for (const std::string& name : names) {
      if (!std::getline(values, cell, ','))
        throw std::runtime_error(file.string() + ": row " + std::to_string(row) + " has too few values");
      columns[name].push_back(std::stod(cell));
    }
  }
  return columns;
}

}  // namespace crushband::io
