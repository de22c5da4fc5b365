#pragma once
// Checked access to one TOML table of an input file: every key is read through a typed accessor
// with its allowed range, and finish() rejects keys nobody read, so a typo is an error instead of
// a silent default. Errors name the file, the dotted key, the value and the allowed range.
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace crushband::scene {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An interval with open or closed ends, printed as in mathematics: (−1, 0.5), [0, 1], (0, inf).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true;
  bool hi_open = true;
  bool contains(double x) const;
  std::string str() const;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range negative() { return {-std::numeric_limits<double>::infinity(), 0.0, true, true}; }
  static Range non_positive() { return {-std::numeric_limits<double>::infinity(), 0.0, true, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
};

class TableReader {
 public:
  // A missing table reads as empty (every key then takes its default or is reported missing).
  TableReader(const toml::table* table, std::filesystem::path file, std::string prefix);

  bool has(std::string_view key) const;
  double number(std::string_view key, const Range& range);
  double number(std::string_view key, const Range& range, double fallback);
  std::optional<double> optional_number(std::string_view key, const Range& range);
  long integer(std::string_view key, long lo, long hi);
  long integer(std::string_view key, long lo, long hi, long fallback);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key);
  // A non-empty array of numbers, each in the range, or of strings.
  std::vector<double> numbers(std::string_view key, const Range& range);
  std::vector<std::string> strings(std::string_view key);
  std::string choice(std::string_view key, std::initializer_list<std::string_view> allowed);
  std::string choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                     std::string_view fallback);
  // One of the named values; the names are the allowed strings, the first pair is the default.
  template <class E>
  E enumeration(std::string_view key, std::initializer_list<std::pair<std::string_view, E>> named) {
    std::vector<std::string_view> names;
    for (const auto& [name, value] : named) names.push_back(name);
    const std::string v = has(key) ? choice_of(key, names) : (read_.emplace(key), std::string(names.front()));
    for (const auto& [name, value] : named)
      if (v == name) return value;
    return named.begin()->second;
  }
  TableReader table(std::string_view key);
  void finish() const;

  [[noreturn]] void fail(std::string_view key, const std::string& value, const std::string& allowed) const;
  const std::filesystem::path& file() const { return file_; }
  std::string dotted(std::string_view key) const;

 private:
  const toml::node* get(std::string_view key);
  std::string choice_of(std::string_view key, std::span<const std::string_view> allowed);
  const toml::table* table_;
  std::filesystem::path file_;
  std::string prefix_;
  std::set<std::string, std::less<>> read_;
};

// Parses a file; syntax errors become InputError with line and column.
toml::table parse_file(const std::filesystem::path& file);

}  // namespace crushband::scene
