#include "scene/ContactReader.hpp"

#include "contact/Registry.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <set>

namespace hf {
namespace {

constexpr Role kRoles[] = {Role::normal, Role::damping, Role::tangential, Role::rolling};

Range range_of(const ParamDecl& p) {
  return {p.lo, p.hi, p.lo_open, p.hi_open};
}

// The keywords of a role's models, each once.
std::vector<std::string> keywords(Role role) {
  std::vector<std::string> out;
  for (const ModelInfo& m : contact_models(role))
    if (std::find(out.begin(), out.end(), m.keyword) == out.end()) out.push_back(m.keyword);
  return out;
}

// "a", "a and b", "a, b and c".
std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t k = 0; k < items.size(); ++k)
    out += (k == 0 ? "" : k + 1 == items.size() ? " and " : ", ") + items[k];
  return out;
}

std::string normal_kind_text(unsigned kinds) {
  std::vector<std::string> names;
  for (const ModelInfo& m : contact_models(Role::normal)) {
    const std::string name = fmt::format("\"{}\"", m.keyword);
    if ((kinds & m.kind) && std::find(names.begin(), names.end(), name) == names.end())
      names.push_back(name);
  }
  return joined(names);
}

// With no contact.damping, the damping model is the one (among those that
// work with the normal law) whose chosen_by key the table gives.
std::string choose_damping(TomlReader& c, const ModelInfo& normal) {
  if (c.has("damping")) return c.string("damping", keywords(Role::damping));
  std::vector<const ModelInfo*> candidates, given;
  std::vector<std::string> keys;
  for (const ModelInfo& m : contact_models(Role::damping)) {
    if (!(m.works_with & normal.kind) || !m.chosen_by) continue;
    candidates.push_back(&m);
    for (const ParamDecl& p : m.params)
      if (std::string_view(p.key) == m.chosen_by)
        keys.push_back(fmt::format("contact.{} [{}]", p.key, p.unit));
    if (c.has(m.chosen_by)) given.push_back(&m);
  }
  if (given.size() == 1) return given[0]->keyword;
  // The only candidate: its own key is then reported missing (read_values).
  if (candidates.size() == 1) return candidates[0]->keyword;
  if (candidates.empty()) c.fail("normal", "no damping model works with this normal law");
  c.fail(candidates[0]->chosen_by, fmt::format("give exactly one of {}", joined(keys)));
}

// The chosen model of each role, in kRoles order.
std::vector<const ModelInfo*> chosen_models(const ContactChoice& ch) {
  return {find_contact_model(Role::normal, ch.normal, ch.clip_normal),
          find_contact_model(Role::damping, ch.damping),
          find_contact_model(Role::tangential, ch.tangential),
          find_contact_model(Role::rolling, ch.rolling)};
}

void check_combination(TomlReader& c, const std::vector<const ModelInfo*>& chosen) {
  const ModelInfo& normal = *chosen[0];
  for (std::size_t r = 1; r < chosen.size(); ++r)
    if (!(chosen[r]->works_with & normal.kind))
      c.fail(role_key(kRoles[r]),
             fmt::format("\"{}\" works with normal = {}, not \"{}\"", chosen[r]->keyword,
                         normal_kind_text(chosen[r]->works_with), normal.keyword));
}

// Every [contact] key a registered model declares, read once: required when
// a chosen model requires it, else its default (so that switching models
// with --set keeps a scene valid).
void read_values(TomlReader& c, const std::vector<const ModelInfo*>& chosen, ContactInputs& in) {
  std::set<std::string> required;
  for (const ModelInfo* m : chosen)
    for (const ParamDecl& p : m->params)
      if (p.required && p.scope == Scope::contact) required.insert(p.key);
  for (Role role : kRoles)
    for (const ModelInfo& m : contact_models(role))
      for (const ParamDecl& p : m.params) {
        if (p.scope != Scope::contact || in.values.count(p.key)) continue;
        in.set(p.key, required.count(p.key) ? c.number(p.key, range_of(p))
                                            : c.number_or(p.key, p.default_value, range_of(p)));
      }
}

} // namespace

void read_material_keys(TomlReader& m, MaterialSpec& spec) {
  for (Role role : kRoles)
    for (const ModelInfo& model : contact_models(role))
      for (const ParamDecl& p : model.params)
        if (p.scope == Scope::material && m.has(p.key) && !spec.values.count(p.key))
          spec.values[p.key] = m.number(p.key, range_of(p));
}

void read_contact(TomlReader& c, SceneSpec& s) {
  ContactChoice& ch = s.contact.choice;
  ch.normal = c.string_or("normal", "hooke", keywords(Role::normal));
  ch.clip_normal = c.boolean_or("clip_normal", false);
  const ModelInfo* normal = find_contact_model(Role::normal, ch.normal, ch.clip_normal);
  if (!normal)
    c.fail("clip_normal", fmt::format("normal = \"{}\" has no {} form", ch.normal,
                                      ch.clip_normal ? "clipped" : "unclipped"));
  ch.damping = choose_damping(c, *normal);
  ch.tangential = c.string_or("tangential", "none", keywords(Role::tangential));
  ch.rolling = c.string_or("rolling", "none", keywords(Role::rolling));
  const auto chosen = chosen_models(ch);
  check_combination(c, chosen);
  read_values(c, chosen, s.contact.inputs);
  c.finish();
}

void require_material_keys(TomlReader& top, const SceneSpec& s) {
  auto tables = top.tables("materials");
  for (const ModelInfo* m : chosen_models(s.contact.choice))
    for (const ParamDecl& p : m->params) {
      if (p.scope != Scope::material) continue;
      for (std::size_t k = 0; k < tables.size(); ++k)
        if (!s.materials[k].values.count(p.key))
          tables[k].fail(p.key, fmt::format("missing (required by contact.{} = \"{}\"): {} [{}]",
                                            role_key(m->role), m->keyword, p.doc, p.unit));
    }
}

} // namespace hf
