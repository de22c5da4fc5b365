#include "crushband/scene/input.hpp"

#include <cmath>
#include <sstream>

namespace crushband::scene {

namespace {
std::string format_number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}

std::string describe(const toml::node& n) {
  std::ostringstream s;
  if (n.is_string()) s << '"' << n.value_or(std::string{}) << '"';
  else if (n.is_table()) s << "a table";
  else if (n.is_array()) s << "an array";
  else
    n.visit([&](auto&& v) {
      if constexpr (toml::is_number<decltype(v)> || toml::is_boolean<decltype(v)>) s << v;
      else s << "a value";
    });
  return s.str();
}
}  // namespace

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

std::string Range::str() const {
  return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

TableReader::TableReader(const toml::table* table, std::filesystem::path file, std::string prefix)
    : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

std::string TableReader::dotted(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

void TableReader::fail(std::string_view key, const std::string& value, const std::string& allowed) const {
  throw InputError(file_.string() + ": key '" + dotted(key) + "' = " + value + ": " + allowed);
}

bool TableReader::has(std::string_view key) const { return table_ && table_->contains(key); }

const toml::node* TableReader::get(std::string_view key) {
  read_.emplace(key);
  return table_ ? table_->get(key) : nullptr;
}

double TableReader::number(std::string_view key, const Range& range) {
  const toml::node* n = get(key);
  if (!n) throw InputError(file_.string() + ": missing key '" + dotted(key) + "' (a number in " + range.str() + ")");
  if (!n->is_number()) fail(key, describe(*n), "must be a number in " + range.str());
  const double x = n->is_integer() ? double(n->as_integer()->get()) : n->as_floating_point()->get();
  if (!range.contains(x)) fail(key, format_number(x), "must be in " + range.str());
  return x;
}

double TableReader::number(std::string_view key, const Range& range, double fallback) {
  return has(key) ? number(key, range) : (read_.emplace(key), fallback);
}

std::optional<double> TableReader::optional_number(std::string_view key, const Range& range) {
  if (!has(key)) return std::nullopt;
  return number(key, range);
}

long TableReader::integer(std::string_view key, long lo, long hi) {
  const toml::node* n = get(key);
  const std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!n) throw InputError(file_.string() + ": missing key '" + dotted(key) + "' (" + allowed + ")");
  if (!n->is_integer()) fail(key, describe(*n), "must be " + allowed);
  const long x = long(n->as_integer()->get());
  if (x < lo || x > hi) fail(key, std::to_string(x), "must be " + allowed);
  return x;
}

long TableReader::integer(std::string_view key, long lo, long hi, long fallback) {
  return has(key) ? integer(key, lo, hi) : (read_.emplace(key), fallback);
}

bool TableReader::boolean(std::string_view key, bool fallback) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  if (!n->is_boolean()) fail(key, describe(*n), "must be true or false");
  return n->as_boolean()->get();
}

std::string TableReader::string(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) throw InputError(file_.string() + ": missing key '" + dotted(key) + "' (a string)");
  if (!n->is_string()) fail(key, describe(*n), "must be a string");
  return n->as_string()->get();
}

namespace {
// The array at the key, non-empty, each element checked by `element` (which throws on a bad one).
template <class T, class Element>
std::vector<T> array_of(TableReader& r, const toml::node* n, std::string_view key, const std::string& allowed,
                        const Element& element) {
  if (!n) throw InputError(r.file().string() + ": missing key '" + r.dotted(key) + "' (" + allowed + ")");
  const toml::array* a = n->as_array();
  if (!a || a->empty()) r.fail(key, describe(*n), "must be " + allowed);
  std::vector<T> out;
  for (std::size_t i = 0; i < a->size(); ++i) out.push_back(element((*a)[i], std::string(key) + "[" + std::to_string(i) + "]"));
  return out;
}
}  // namespace

std::vector<double> TableReader::numbers(std::string_view key, const Range& range) {
  const std::string allowed = "a non-empty array of numbers in " + range.str();
  return array_of<double>(*this, get(key), key, allowed, [&](const toml::node& e, const std::string& at) {
    if (!e.is_number()) fail(at, describe(e), "must be a number in " + range.str());
    const double x = e.is_integer() ? double(e.as_integer()->get()) : e.as_floating_point()->get();
    if (!range.contains(x)) fail(at, format_number(x), "must be in " + range.str());
    return x;
  });
}

std::vector<std::string> TableReader::strings(std::string_view key) {
  return array_of<std::string>(*this, get(key), key, "a non-empty array of strings",
                               [&](const toml::node& e, const std::string& at) {
                                 if (!e.is_string()) fail(at, describe(e), "must be a string");
                                 return std::string(e.as_string()->get());
                               });
}

std::string TableReader::choice(std::string_view key, std::initializer_list<std::string_view> allowed) {
  return choice_of(key, std::span<const std::string_view>(allowed.begin(), allowed.size()));
}

std::string TableReader::choice_of(std::string_view key, std::span<const std::string_view> allowed) {
  std::string options;
  for (auto a : allowed) options += (options.empty() ? "\"" : ", \"") + std::string(a) + "\"";
  if (!has(key)) throw InputError(file_.string() + ": missing key '" + dotted(key) + "' (one of " + options + ")");
  const toml::node* n = get(key);
  if (!n->is_string()) fail(key, describe(*n), "must be one of " + options);
  const std::string v = n->as_string()->get();
  for (auto a : allowed)
    if (v == a) return v;
  fail(key, describe(*n), "must be one of " + options);
}

std::string TableReader::choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                                std::string_view fallback) {
  return has(key) ? choice(key, allowed) : (read_.emplace(key), std::string(fallback));
}

TableReader TableReader::table(std::string_view key) {
  const toml::node* n = get(key);
  if (n && !n->is_table()) fail(key, describe(*n), "must be a table");
  return TableReader(n ? n->as_table() : nullptr, file_, dotted(key));
}

void TableReader::finish() const {
  if (!table_) return;
  for (const auto& [k, v] : *table_) {
    if (!read_.contains(k.str()))
      throw InputError(file_.string() + ": unknown key '" + dotted(k.str()) + "'" +
                       (prefix_.empty() ? "" : " in [" + prefix_ + "]"));
  }
}

toml::table parse_file(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw InputError(file.string() + ": no such file");
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << file.string() << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw InputError(s.str());
  }
}

}  // namespace crushband::scene
