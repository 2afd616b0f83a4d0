#include "scene/ContactDoc.hpp"

#include "contact/Registry.hpp"
#include "scene/TomlReader.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <vector>

namespace hf {
namespace {

constexpr Role kRoles[] = {Role::normal, Role::damping, Role::tangential, Role::rolling};

std::string quoted_keywords(Role role) {
  std::vector<std::string> seen;
  std::string out;
  for (const ModelInfo& m : contact_models(role)) {
    if (std::find(seen.begin(), seen.end(), m.keyword) != seen.end()) continue;
    out += (seen.empty() ? "" : ", ") + fmt::format("\"{}\"", m.keyword);
    seen.emplace_back(m.keyword);
  }
  return out;
}

// One row per key, over every model that declares it.
struct KeyRow {
  const ParamDecl* decl = nullptr;
  std::vector<std::string> required_by, used_by;
};

std::map<std::string, KeyRow> key_rows(Scope scope) {
  std::map<std::string, KeyRow> rows;
  for (Role role : kRoles)
    for (const ModelInfo& m : contact_models(role))
      for (const ParamDecl& p : m.params) {
        if (p.scope != scope) continue;
        KeyRow& row = rows[p.key];
        if (!row.decl) row.decl = &p;
        auto& list = p.required ? row.required_by : row.used_by;
        const std::string name = fmt::format("`{}`", m.keyword);
        if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
      }
  return rows;
}

// A table cell: "|" escaped.
std::string cell(std::string_view text) {
  std::string out;
  for (char c : text)
    out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v)
    out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string key_table_rows(Scope scope) {
  std::string out;
  for (const auto& [key, row] : key_rows(scope)) {
    const ParamDecl& p = *row.decl;
    const Range range{p.lo, p.hi, p.lo_open, p.hi_open};
    const std::string fallback =
        row.required_by.empty()
            ? fmt::format("{:.6g}", p.default_value)
            : "required by " + joined(row.required_by) +
                  (scope == Scope::contact ? fmt::format("; else {:.6g}", p.default_value) : "");
    std::vector<std::string> models = row.required_by;
    models.insert(models.end(), row.used_by.begin(), row.used_by.end());
    out += fmt::format("| `{}` | number in {} | {} | [{}] {} (read by {}) |\n", key, range.text(),
                       fallback, p.unit, cell(p.doc), joined(models));
  }
  return out;
}

std::string reads_text(const ModelInfo& m) {
  std::vector<std::string> r;
  if (m.needs_r_eff) r.emplace_back("R*");
  if (m.needs_rotation) r.emplace_back("w_i - w_j, inertias");
  return r.empty() ? "-" : joined(r);
}

std::string models_table() {
  std::string out = "| role | keyword | works with normal | reads | history [doubles] | law |\n"
                    "|---|---|---|---|---|---|\n";
  for (Role role : kRoles)
    for (const ModelInfo& m : contact_models(role)) {
      std::vector<std::string> normals;
      for (const ModelInfo& n : contact_models(Role::normal))
        if ((m.works_with & n.kind) &&
            std::find(normals.begin(), normals.end(), n.keyword) == normals.end())
          normals.emplace_back(n.keyword);
      out +=
          fmt::format("| {} | `{}`{} | {} | {} | {} | {} |\n", role_key(role), m.keyword,
                      m.clips ? " (clip_normal)" : "", role == Role::normal ? "-" : joined(normals),
                      reads_text(m), m.history_size, cell(m.doc));
    }
  return out;
}

// "`restitution` -> `restitution`, `gamma_n` -> `mass_scaled`".
std::string damping_choosers() {
  std::vector<std::string> keys;
  for (const ModelInfo& m : contact_models(Role::damping))
    if (m.chosen_by) keys.push_back(fmt::format("`{}` -> `{}`", m.chosen_by, m.keyword));
  return joined(keys);
}

} // namespace

std::string contact_tables_markdown() {
  std::string out = "| key | type | default | meaning |\n|---|---|---|---|\n";
  out += fmt::format("| `normal` | {} | \"hooke\" | the normal law (models below) |\n",
                     quoted_keywords(Role::normal));
  out += "| `clip_normal` | bool | false | clip the total normal force at zero, for the normal "
         "laws that have a clipped form |\n";
  out += fmt::format("| `damping` | {} | by the key given | the normal damping; without it, the "
                     "model (among those that work with `normal`) whose key the table gives: "
                     "{} |\n",
                     quoted_keywords(Role::damping), damping_choosers());
  out += fmt::format("| `tangential` | {} | \"none\" | the tangential law |\n",
                     quoted_keywords(Role::tangential));
  out += fmt::format("| `rolling` | {} | \"none\" | rolling resistance |\n",
                     quoted_keywords(Role::rolling));
  out += key_table_rows(Scope::contact);
  return out + "\n" + models_table();
}

std::string material_keys_markdown() {
  if (key_rows(Scope::material).empty())
    return "No registered contact model reads a material key.\n";
  std::string out = "| key | type | meaning |\n|---|---|---|\n";
  for (const auto& [key, row] : key_rows(Scope::material)) {
    const ParamDecl& p = *row.decl;
    const Range range{p.lo, p.hi, p.lo_open, p.hi_open};
    out += fmt::format("| `{}` | number in {} | [{}] {}; required by {} |\n", key, range.text(),
                       p.unit, cell(p.doc), joined(row.required_by));
  }
  return out;
}

std::string with_contact_tables(const std::string& text) {
  std::string out = text;
  for (const auto& [name, body] :
       {std::pair<std::string, std::string>{"contact", contact_tables_markdown()},
        {"materials", material_keys_markdown()}}) {
    const std::string begin = "<!-- contact-models:" + name + " -->\n";
    const std::string end = "<!-- contact-models:end -->";
    const auto b = out.find(begin);
    const auto e = b == std::string::npos ? b : out.find(end, b);
    if (e == std::string::npos)
      throw std::runtime_error("no \"" + begin.substr(0, begin.size() - 1) + "\" ... \"" + end +
                               "\" block");
    out.replace(b + begin.size(), e - b - begin.size(), body);
  }
  return out;
}

} // namespace hf
