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
  // Continues an existing file with the same header through its row whose first value is
  // keep_through (the checkpoint a run resumes from), dropping the rows after it and a last row
  // cut short by a crash. Throws FormatError when that row is missing or an earlier one is
  // damaged, so a resumed curve never has a gap, a broken or a repeated row.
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
  void flush();  // throws WriteError naming the file when the system refused the write
  std::FILE* out_ = nullptr;
  std::size_t columns_ = 0;
  std::filesystem::path file_;
};

// The numeric columns of a CSV file with a header, by name; a cell that is not a finite number
// is a FormatError naming the row and column.
std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& file);

}  // namespace crushband::io
