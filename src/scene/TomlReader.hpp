#pragma once
// Checked access to one TOML table. Every failure is an InputError of the form
// "file:line: key: message"; finish() refuses keys nobody asked for.
#include "core/Vec3.hpp"

#include <toml++/toml.h>

#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace hf {

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  static Range positive() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range any() { return {}; }
  bool contains(double v) const;
  std::string text() const;
};

class TomlReader {
public:
  // prefix: the dotted path of this table, e.g. "contact." or "walls[2]."
  // origins: keys set on the command line ("contact.mu" -> "--set contact.mu=0.3"),
  // so that their errors name the override instead of the file.
  using Origins = std::map<std::string, std::string, std::less<>>;
  TomlReader(const toml::table& table, std::string prefix, std::string file,
             const Origins* origins = nullptr);

  bool has(std::string_view key) const { return m_table->contains(key); }
  double number(std::string_view key, const Range& range);
  double number_or(std::string_view key, double fallback, const Range& range);
  std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi);
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t lo,
                          std::int64_t hi);
  bool boolean_or(std::string_view key, bool fallback);
  std::string string(std::string_view key, const std::vector<std::string>& allowed = {});
  std::string string_or(std::string_view key, std::string fallback,
                        const std::vector<std::string>& allowed = {});
  Vec3 vec3(std::string_view key);
  Vec3 vec3_or(std::string_view key, const Vec3& fallback);
  std::vector<double> numbers(std::string_view key, std::size_t count, const Range& range);
  // An array of `count` integers in [lo, hi] (1.5 or 1e300 is refused, not cast).
  std::vector<std::int64_t> integers(std::string_view key, std::size_t count, std::int64_t lo,
                                     std::int64_t hi);
  std::optional<TomlReader> table(std::string_view key);
  std::vector<TomlReader> tables(std::string_view key); // an array of tables

  void finish() const; // unknown keys -> InputError
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  std::string location(std::string_view key) const; // "file:line"
  const std::string& prefix() const { return m_prefix; }

private:
  const toml::node& need(std::string_view key);
  std::string location_of(const toml::node& node) const;
  const toml::table* m_table;
  std::string m_prefix, m_file;
  const Origins* m_origins;
  std::set<std::string, std::less<>> m_used;
};

} // namespace hf
