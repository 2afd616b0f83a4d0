#pragma once
// How a contact sub-model declares itself, once, in its own header: its role,
// its scene keyword, its doc line, its parameters (units, defaults, allowed
// ranges), the normal laws it works with and the geometry it reads. The scene
// loader, the build, the registry and docs/scene-format.md's tables are driven
// from these declarations (docs/adding-a-contact-model.md). The pattern is
// LAMMPS GRANULAR's: one GranSubModStyle line per sub-model, with the number of
// coefficients, the history size and whether it needs the contact radius.
//
// A header in contact/normal, damping, tangential or rolling registers a model
// with a line `HF_CONTACT_MODEL(TypeName)` after its struct; CMake collects
// those lines into each role's list (src/contact/CMakeLists.cmake).
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#define HF_CONTACT_MODEL(type) static_assert(sizeof(type) > 0, #type " is a contact model")

namespace hf {

enum class Role { normal, damping, tangential, rolling };

// Where a parameter is given: in [contact], or in each [[materials]] table.
enum class Scope { contact, material };

// The normal laws' kinds; every other model says which it works with.
inline constexpr unsigned kLinearNormal = 1;   // F = k_n delta (+ damping)
inline constexpr unsigned kHertzianNormal = 2; // F ~ delta^(3/2)
inline constexpr unsigned kAnyNormal = kLinearNormal | kHertzianNormal;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct ParamDecl {
  const char* key;
  const char* unit; // SI, "-" when dimensionless
  const char* doc;
  bool required;        // when the model is chosen; otherwise default_value
  double default_value; // [unit]
  double lo = 0, hi = kInf;
  bool lo_open = true, hi_open = false; // the default range is (0, inf)
  Scope scope = Scope::contact;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

// A required parameter (range (lo, hi] by default), and one with a default
// (range [lo, hi] by default).
constexpr ParamDecl required_param(const char* key, const char* unit, const char* doc,
                                   double lo = 0, double hi = kInf, bool lo_open = true,
                                   bool hi_open = false) {
  return {key, unit, doc, true, 0.0, lo, hi, lo_open, hi_open, Scope::contact};
}
constexpr ParamDecl default_param(const char* key, const char* unit, const char* doc,
                                  double fallback, double lo = 0, double hi = kInf,
                                  bool lo_open = false, bool hi_open = false) {
  return {key, unit, doc, false, fallback, lo, hi, lo_open, hi_open, Scope::contact};
}
// Required in every [[materials]] table when the model is chosen.
constexpr ParamDecl material_param(const char* key, const char* unit, const char* doc,
                                   double lo = 0, double hi = kInf, bool lo_open = true,
                                   bool hi_open = false) {
  return {key, unit, doc, true, 0.0, lo, hi, lo_open, hi_open, Scope::material};
}

// The numbers a scene gives the chosen models: every declared [contact] key
// (its default when absent), and each material's keys. A model forms its
// parameters for one pair of materials (i, j): in[key] is a [contact] key or
// material i's, in.partner(key) material j's. A key in `values` serves both
// sides (a program that builds a law without a scene, or one material).
class ContactInputs {
public:
  using Values = std::map<std::string, double, std::less<>>;
  Values values;
  std::vector<Values> materials; // by material index
  double operator[](std::string_view key) const { return find(key, m_side_i); }
  double partner(std::string_view key) const { return find(key, m_side_j); }
  void set(const std::string& key, double v) { values[key] = v; }
  // The same inputs, for the contact of a material-i grain with a material-j
  // grain (a wall counts as the grain's own material: i = j).
  ContactInputs for_pair(int i, int j) const {
    ContactInputs out = *this;
    out.m_side_i = i;
    out.m_side_j = j;
    return out;
  }
  int material_count() const { return materials.empty() ? 1 : int(materials.size()); }

private:
  int m_side_i = -1, m_side_j = -1;
  double find(std::string_view key, int side) const {
    if (const auto it = values.find(key); it != values.end()) return it->second;
    if (side >= 0 && side < int(materials.size()))
      if (const auto it = materials[side].find(key); it != materials[side].end()) return it->second;
    throw std::logic_error("contact model reads \"" + std::string(key) +
                           "\", which no chosen model declares");
  }
};

// A contact's reduced mass [kg] and radius [m], where the time step is set.
struct ContactPair {
  double m_eff;
  double r_eff;
};

// Collision time of that contact, as its normal law gives it.
struct ContactTime {
  double t_c = kInf;       // [s]
  double c_n = 0;          // damping coefficient at the start of the contact [kg/s]
  bool overdamped = false; // no rebound: t_c undefined
};

// What the registry, loader and docs read of a model (model_info<M>()).
struct ModelInfo {
  Role role;
  const char* keyword;
  const char* doc;
  std::span<const ParamDecl> params;
  unsigned kind;         // normal models: kLinearNormal or kHertzianNormal
  unsigned works_with;   // other roles: the normal kinds they accept
  bool clips;            // normal models: total force clipped at zero
  const char* chosen_by; // damping: the key whose presence chooses it
  bool needs_r_eff;      // reads R* = R_i R_j / (R_i + R_j)
  bool needs_rotation;   // reads w_i - w_j and the inertias
  int history_size;      // doubles per contact
};

// Whether model M reads a material key (its parameters then differ by pair).
template <class M> constexpr bool reads_materials() {
  for (const ParamDecl& p : M::params)
    if (p.scope == Scope::material) return true;
  return false;
}

template <class M> constexpr ModelInfo model_info() {
  ModelInfo m{M::role, M::name,    M::doc, std::span<const ParamDecl>(M::params),
              0,       kAnyNormal, false,  nullptr,
              false,   false,      0};
  if constexpr (requires { M::kind; }) m.kind = M::kind;
  if constexpr (requires { M::works_with; }) m.works_with = M::works_with;
  if constexpr (requires { M::clips; }) m.clips = M::clips;
  if constexpr (requires { M::chosen_by; }) m.chosen_by = M::chosen_by;
  if constexpr (requires { M::needs_r_eff; }) m.needs_r_eff = M::needs_r_eff;
  if constexpr (requires { M::needs_rotation; }) m.needs_rotation = M::needs_rotation;
  if constexpr (requires { M::history_size; }) m.history_size = M::history_size;
  return m;
}

} // namespace hf
