#include "scene/TomlReader.hpp"

#include "core/Error.hpp"

#include <fmt/core.h>

#include <cmath>
#include <sstream>

namespace hf {

namespace {
std::string type_name(const toml::node& n) {
  std::ostringstream os;
  os << n.type();
  return os.str();
}
} // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::text() const {
  const auto bound = [](double b) {
    return std::isinf(b) ? std::string("inf") : fmt::format("{}", b);
  };
  return fmt::format("{}{}, {}{}", lo_open || std::isinf(lo) ? "(" : "[", bound(lo), bound(hi),
                     hi_open || std::isinf(hi) ? ")" : "]");
}

TomlReader::TomlReader(const toml::table& table, std::string prefix, std::string file,
                       const Origins* origins)
    : m_table(&table), m_prefix(std::move(prefix)), m_file(std::move(file)), m_origins(origins) {}

std::string TomlReader::location_of(const toml::node& node) const {
  const auto& src = node.source();
  const std::string file = src.path ? *src.path : m_file;
  if (src.begin.line == 0) return file;
  return fmt::format("{}:{}", file, src.begin.line);
}

std::string TomlReader::location(std::string_view key) const {
  if (m_origins) {
    const auto it = m_origins->find(m_prefix + std::string(key));
    if (it != m_origins->end()) return it->second;
  }
  if (const toml::node* n = m_table->get(key)) return location_of(*n);
  return location_of(*m_table);
}

void TomlReader::fail(std::string_view key, const std::string& message) const {
  throw InputError(fmt::format("{}: {}{}: {}", location(key), m_prefix, key, message));
}

const toml::node& TomlReader::need(std::string_view key) {
  m_used.emplace(key);
  const toml::node* n = m_table->get(key);
  if (!n) fail(key, "missing (required)");
  return *n;
}

// A TOML number as a double. toml++'s value<double>() is empty for an
// integer that a double cannot hold exactly (9223372036854775807), which
// reached users as "bad optional access"; the nearest double is what the
// range checks need.
static double number_value(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  return static_cast<double>(n.as_integer()->get());
}

double TomlReader::number(std::string_view key, const Range& range) {
  const toml::node& n = need(key);
  if (!n.is_number()) fail(key, "expected a number, got " + type_name(n));
  const double v = number_value(n);
  if (!range.contains(v)) fail(key, fmt::format("{} is out of range, allowed {}", v, range.text()));
  return v;
}

double TomlReader::number_or(std::string_view key, double fallback, const Range& range) {
  m_used.emplace(key);
  return has(key) ? number(key, range) : fallback;
}

std::int64_t TomlReader::integer(std::string_view key, std::int64_t lo, std::int64_t hi) {
  const toml::node& n = need(key);
  if (!n.is_integer()) fail(key, "expected an integer, got " + type_name(n));
  const std::int64_t v = n.value<std::int64_t>().value();
  if (v < lo || v > hi) fail(key, fmt::format("{} is out of range, allowed [{}, {}]", v, lo, hi));
  return v;
}

std::int64_t TomlReader::integer_or(std::string_view key, std::int64_t fallback, std::int64_t lo,
                                    std::int64_t hi) {
  m_used.emplace(key);
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool TomlReader::boolean_or(std::string_view key, bool fallback) {
  m_used.emplace(key);
  if (!has(key)) return fallback;
  const toml::node& n = need(key);
  if (!n.is_boolean()) fail(key, "expected true or false, got " + type_name(n));
  return n.value<bool>().value();
}

std::string TomlReader::string(std::string_view key, const std::vector<std::string>& allowed) {
  const toml::node& n = need(key);
  if (!n.is_string()) fail(key, "expected a string, got " + type_name(n));
  std::string v = n.value<std::string>().value();
  if (!allowed.empty()) {
    bool ok = false;
    for (const auto& a : allowed)
      ok = ok || a == v;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed)
        list += (list.empty() ? "\"" : ", \"") + a + "\"";
      fail(key, fmt::format("\"{}\" is not one of {}", v, list));
    }
  }
  return v;
}

std::string TomlReader::string_or(std::string_view key, std::string fallback,
                                  const std::vector<std::string>& allowed) {
  m_used.emplace(key);
  return has(key) ? string(key, allowed) : fallback;
}

std::vector<double> TomlReader::numbers(std::string_view key, std::size_t count,
                                        const Range& range) {
  const toml::node& n = need(key);
  const toml::array* a = n.as_array();
  if (!a || a->size() != count) fail(key, fmt::format("expected an array of {} numbers", count));
  std::vector<double> out;
  for (const auto& e : *a) {
    if (!e.is_number()) fail(key, fmt::format("expected an array of {} numbers", count));
    const double v = number_value(e);
    if (!range.contains(v))
      fail(key, fmt::format("element {} is out of range, allowed {}", v, range.text()));
    out.push_back(v);
  }
  return out;
}

std::vector<std::int64_t> TomlReader::integers(std::string_view key, std::size_t count,
                                               std::int64_t lo, std::int64_t hi) {
  const toml::node& n = need(key);
  const toml::array* a = n.as_array();
  if (!a || a->size() != count) fail(key, fmt::format("expected an array of {} integers", count));
  std::vector<std::int64_t> out;
  for (const auto& e : *a) {
    if (!e.is_integer())
      fail(key, fmt::format("expected an array of {} integers, got {}", count, type_name(e)));
    const std::int64_t v = e.value<std::int64_t>().value();
    if (v < lo || v > hi)
      fail(key, fmt::format("element {} is out of range, allowed [{}, {}]", v, lo, hi));
    out.push_back(v);
  }
  return out;
}

Vec3 TomlReader::vec3(std::string_view key) {
  const auto v = numbers(key, 3, Range::any());
  return {v[0], v[1], v[2]};
}

Vec3 TomlReader::vec3_or(std::string_view key, const Vec3& fallback) {
  m_used.emplace(key);
  return has(key) ? vec3(key) : fallback;
}

std::optional<TomlReader> TomlReader::table(std::string_view key) {
  m_used.emplace(key);
  const toml::node* n = m_table->get(key);
  if (!n) return std::nullopt;
  if (!n->is_table()) fail(key, "expected a table");
  return TomlReader(*n->as_table(), m_prefix + std::string(key) + ".", m_file, m_origins);
}

std::vector<TomlReader> TomlReader::tables(std::string_view key) {
  m_used.emplace(key);
  std::vector<TomlReader> out;
  const toml::node* n = m_table->get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) fail(key, fmt::format("expected an array of tables ([[{}]])", key));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = (*a)[i].as_table();
    if (!t) fail(key, fmt::format("expected an array of tables ([[{}]])", key));
    out.emplace_back(*t, fmt::format("{}{}[{}].", m_prefix, key, i), m_file, m_origins);
  }
  return out;
}

void TomlReader::finish() const {
  for (auto&& [k, v] : *m_table) {
    if (!m_used.contains(k.str()))
      throw InputError(fmt::format("{}: {}{}: unknown key", location_of(v), m_prefix, k.str()));
  }
}

} // namespace hf
