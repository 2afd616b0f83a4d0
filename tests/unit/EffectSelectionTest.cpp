// Only the named effects cost memory: no contact history is allocated when
// no sub-model keeps history, the constant-torque rolling role adds none, and
// the spring-dashpot rolling role adds its 3 doubles.
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <utility>

namespace hf {

TEST(EffectSelection, NoHistoryMemoryWithoutAHistoryModel) {
  for (const char* law : {"none", "linear_nohistory"}) {
    auto built = test::build_scene(
        "settle_box", {std::string("contact.tangential=") + law, "contact.rolling=none"});
    built.sim->step(200);
    EXPECT_EQ(built.sim->contact().history_per_contact(), 0) << law;
    EXPECT_EQ(built.sim->contact().history_bytes(), 0u) << law;
  }
}

TEST(EffectSelection, CundallStrackKeepsThreeDoublesPerContactAndRollingNone) {
  for (const char* rolling : {"none", "constant_torque"}) {
    auto built = test::build_scene("settle_box", {std::string("contact.rolling=") + rolling});
    built.sim->step(200);
    EXPECT_EQ(built.sim->contact().history_per_contact(), 3) << rolling;
    // One slot per candidate pair and wall candidate, 3 doubles each.
    const std::size_t pairs = built.sim->pairs().pairs();
    EXPECT_GE(built.sim->contact().history_bytes(), pairs * 3 * sizeof(double)) << rolling;
  }
}

TEST(EffectSelection, SpringDashpotRollingKeepsThreeDoublesMore) {
  const std::pair<const char*, int> cases[] = {{"linear_history", 6}, {"linear_nohistory", 3}};
  for (const auto& [law, doubles] : cases) {
    auto built = test::build_scene(
        "settle_box", {std::string("contact.tangential=") + law, "contact.rolling=spring_dashpot"});
    built.sim->step(200);
    EXPECT_EQ(built.sim->contact().history_per_contact(), doubles) << law;
    const std::size_t pairs = built.sim->pairs().pairs();
    EXPECT_GE(built.sim->contact().history_bytes(), pairs * doubles * sizeof(double)) << law;
  }
}

} // namespace hf
