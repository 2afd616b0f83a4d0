// The contact models' declarations (contact/ModelDecl.hpp) are consistent,
// and the registry builds a pass for every combination they allow.
#include "contact/Registry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

namespace hf {
namespace {

constexpr Role kRoles[] = {Role::normal, Role::damping, Role::tangential, Role::rolling};

TEST(ModelDecl, KeywordsAreUniqueWithinARole) {
  for (Role role : kRoles) {
    std::set<std::pair<std::string, bool>> seen;
    for (const ModelInfo& m : contact_models(role))
      EXPECT_TRUE(seen.insert({m.keyword, m.clips}).second) << role_key(role) << " " << m.keyword;
  }
}

TEST(ModelDecl, AKeyDeclaredByTwoModelsHasOneDeclaration) {
  std::map<std::string, ParamDecl> first;
  for (Role role : kRoles)
    for (const ModelInfo& m : contact_models(role))
      for (const ParamDecl& p : m.params) {
        const auto [it, fresh] = first.emplace(p.key, p);
        if (fresh) continue;
        const ParamDecl& q = it->second;
        EXPECT_STREQ(p.unit, q.unit) << p.key;
        EXPECT_EQ(p.lo, q.lo) << p.key;
        EXPECT_EQ(p.hi, q.hi) << p.key;
        EXPECT_EQ(p.lo_open, q.lo_open) << p.key;
        EXPECT_EQ(p.hi_open, q.hi_open) << p.key;
        EXPECT_EQ(p.scope, q.scope) << p.key;
        EXPECT_EQ(p.default_value, q.default_value) << p.key << " (" << m.keyword << ")";
      }
}

TEST(ModelDecl, EveryDefaultLiesInItsRange) {
  for (Role role : kRoles)
    for (const ModelInfo& m : contact_models(role))
      for (const ParamDecl& p : m.params)
        if (!p.required) {
          EXPECT_TRUE(p.contains(p.default_value)) << m.keyword << " " << p.key;
        }
}

// A value inside each declared range: the default, or one inside (lo, hi).
ContactInputs valid_inputs() {
  ContactInputs in;
  for (Role role : kRoles)
    for (const ModelInfo& m : contact_models(role))
      for (const ParamDecl& p : m.params) {
        const double v = !p.required        ? p.default_value
                         : std::isinf(p.hi) ? p.lo + 1.0
                                            : 0.5 * (p.lo + p.hi);
        EXPECT_TRUE(p.contains(v)) << p.key;
        in.set(p.key, v);
      }
  return in;
}

TEST(ModelDecl, TheRegistryBuildsEveryCombinationTheDeclarationsAllow) {
  const ContactInputs in = valid_inputs();
  int built = 0;
  for (const ModelInfo& n : contact_models(Role::normal))
    for (const ModelInfo& d : contact_models(Role::damping))
      for (const ModelInfo& t : contact_models(Role::tangential))
        for (const ModelInfo& r : contact_models(Role::rolling)) {
          ContactChoice c{n.keyword, n.clips, d.keyword, t.keyword, r.keyword};
          const bool allowed =
              (d.works_with & n.kind) && (t.works_with & n.kind) && (r.works_with & n.kind);
          const std::string name =
              std::string(n.keyword) + "/" + d.keyword + "/" + t.keyword + "/" + r.keyword;
          if (!allowed) {
            EXPECT_THROW(make_contact_pass(c, in, false, true), std::logic_error) << name;
            continue;
          }
          for (bool periodic : {false, true}) {
            const auto pass = make_contact_pass(c, in, periodic, !periodic);
            ASSERT_NE(pass, nullptr) << name;
            EXPECT_NE(pass->law_name().find(n.keyword), std::string::npos) << name;
            EXPECT_NE(pass->law_name().find(d.keyword), std::string::npos) << name;
            EXPECT_EQ(pass->history_per_contact(), t.history_size + r.history_size) << name;
            const ContactTime tc = pass->collision_time({1e-6, 1e-3});
            EXPECT_TRUE(tc.overdamped || (tc.t_c > 0 && std::isfinite(tc.t_c))) << name;
          }
          ++built;
        }
  EXPECT_GE(built, 18); // hooke, clipped or not: 2 dampings x 3 tangential x 3 rolling
}

} // namespace
} // namespace hf
