#include "scene/Overrides.hpp"

#include "core/Error.hpp"

#include <fmt/core.h>

#include <cctype>
#include <memory>

namespace hf {

std::string apply_override(toml::table& scene, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set {}: expected key=value", assignment));
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  auto source = std::make_shared<const std::string>("--set " + assignment);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, std::string_view(*source));
  } catch (const toml::parse_error&) {
    // Not a TOML value: the text itself, as a string (built, not parsed, so
    // a quote or backslash in it is kept as typed and cannot fail).
    parsed = toml::table{};
    parsed.insert("v", value);
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  toml::table* table = &scene;
  std::string key;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    toml::node* next = table->get(parts[k]);
    if (!next) {
      table->insert(parts[k], toml::table{});
      next = table->get(parts[k]);
    }
    if (auto* arr = next->as_array()) {
      const std::string& idx = parts[k + 1];
      if (idx.empty() || !std::isdigit(static_cast<unsigned char>(idx[0])) || k + 2 >= parts.size())
        throw InputError(fmt::format("--set {}: {} is an array; give an index, e.g. {}.0.key",
                                     assignment, parts[k], parts[k]));
      const std::size_t i = std::stoul(idx);
      if (i >= arr->size() || !(*arr)[i].is_table())
        throw InputError(fmt::format("--set {}: {} has no element {}", assignment, parts[k], i));
      table = (*arr)[i].as_table();
      key += parts[k] + "[" + idx + "].";
      ++k;
      continue;
    }
    table = next->as_table();
    if (!table) throw InputError(fmt::format("--set {}: {} is not a table", assignment, parts[k]));
    key += parts[k] + ".";
  }
  table->insert_or_assign(parts.back(), *parsed.get("v"));
  return key + parts.back();
}

} // namespace hf
