#pragma once
// A CSV file with a header, written row by row and flushed, so an interrupted run keeps every
// row it wrote.
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace crushband::io {

class CsvWriter {
 public:
  CsvWriter(const std::filesystem::path& file, std::vector<std::string> columns);
  // Continues an existing file with the same header, dropping rows whose first value exceeds
  // keep_through (those written after the checkpoint a run resumes from).
  CsvWriter(const std::filesystem::path& file, std::vector<std::string> columns, double keep_through);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void row(std::span<const double> values);
  void row(std::initializer_list<double> values) { row(std::span<const double>(values.begin(), values.size())); }
  // A row of a table with text cells (quoted when they hold a comma or a quote).
  void row(const std::vector<std::string>& cells);
  std::size_t columns() const { return columns_; }

 private:
  std::FILE* out_ = nullptr;
  std::size_t columns_ = 0;
  std::filesystem::path file_;
};

// The numeric columns of a CSV file with a header, by name.
std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& file);

}  // namespace crushband::io
