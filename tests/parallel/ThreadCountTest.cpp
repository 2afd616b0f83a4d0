#include "support/TestSupport.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>

namespace hf {

// The per-pair force buffer is reduced per particle in a fixed order, so the
// thread count must not change a single bit of the state.
TEST(ThreadCount, SettleBoxStateIsBitIdenticalForOneAndTwoThreads) {
  // 20,000 steps of the pour: contacts, walls, rebuilds and spatial sorts.
  const auto one = test::run("settle_box", {}, 1, 20000);
  const auto two = test::run("settle_box", {}, 2, 20000);
  EXPECT_EQ(one["threads"].get<int>(), 1);
  EXPECT_EQ(two["threads"].get<int>(), 2);
  EXPECT_GT(one["neighbor_rebuilds"].get<int>(), 10);
  EXPECT_EQ(one["state_sha256"], two["state_sha256"]);
}

TEST(ThreadCount, SettleBoxWithSpringDashpotRollingIsBitIdenticalForOneAndTwoThreads) {
  // The rolling spring's history carried through the same rebuilds and sorts.
  const auto one = test::run("settle_box", {"contact.rolling=spring_dashpot"}, 1, 20000);
  const auto two = test::run("settle_box", {"contact.rolling=spring_dashpot"}, 2, 20000);
  EXPECT_GT(one["neighbor_rebuilds"].get<int>(), 10);
  EXPECT_EQ(one["state_sha256"], two["state_sha256"]);
  EXPECT_NE(one["state_sha256"], test::run("settle_box", {}, 1, 20000)["state_sha256"])
      << "the rolling model was not switched";
}

} // namespace hf

namespace hf {

TEST(ThreadCount, ChannelWithHopperAndOutletIsBitIdenticalForOneAndTwoThreads) {
  // ssh_quick's first 0.3 s: insertions, removals, rough base, 4 walls.
  const auto one = test::run("ssh_quick", {"time.duration=0.3"}, 1);
  const auto two = test::run("ssh_quick", {"time.duration=0.3"}, 2);
  EXPECT_GT(one["particles"].get<int>(), 1024) << "too few grains to run on two threads";
  EXPECT_GT(one["observables"]["inserted"].get<double>(), 1000);
  EXPECT_EQ(one["state_sha256"], two["state_sha256"]);
  // The observers' results too: the coarse-grained fields are summed column
  // by column in one order, whichever thread takes a column.
  EXPECT_TRUE(one["observables"].contains("heap_area_cg_final_m2"));
  EXPECT_EQ(one["observables"].dump(), two["observables"].dump());
}

} // namespace hf

namespace hf {

// A run left to choose its threads changes their number between steps when
// the machine's load changes (core/CoreShare): 1 and 2 threads taking turns
// every 250 steps must give the state of one thread throughout.
TEST(ThreadCount, ChangingTheThreadCountBetweenStepsChangesNoBit) {
  auto run = [](bool alternate) {
    BuiltScene b = test::build_scene("ssh_quick", {"time.duration=0.3"});
    Simulation& sim = *b.sim;
    for (int chunk = 0; sim.step_count() < b.derived.steps; ++chunk) {
      omp_set_num_threads(alternate && chunk % 2 ? 2 : 1);
      sim.step(std::min<std::int64_t>(250, b.derived.steps - sim.step_count()));
    }
    EXPECT_GT(sim.particles().size(), 1024u) << "too few grains to run on two threads";
    return sim.state_sha256();
  };
  EXPECT_EQ(run(true), run(false));
}

} // namespace hf

namespace hf {

// [numerics] precision = "mixed" (docs/precision.md): the float law runs the
// same IEEE operations in every lane, and the sums keep their one order, so
// the thread count changes no bit there either. The settle box with rolling
// (tangential spring and rolling spring in float), then the channel (its
// law, hopper and outlet).
TEST(ThreadCount, MixedPrecisionIsBitIdenticalForOneAndTwoThreads) {
  const std::vector<std::string> rolling{"contact.rolling=spring_dashpot",
                                         "numerics.precision=mixed"};
  const auto one = test::run("settle_box", rolling, 1, 20000);
  const auto two = test::run("settle_box", rolling, 2, 20000);
  EXPECT_GT(one["neighbor_rebuilds"].get<int>(), 10);
  EXPECT_EQ(one["state_sha256"], two["state_sha256"]);
  EXPECT_NE(one["state_sha256"],
            test::run("settle_box", {"contact.rolling=spring_dashpot"}, 1, 20000)["state_sha256"])
      << "the precision was not switched";
  const std::vector<std::string> channel{"time.duration=0.3", "numerics.precision=mixed"};
  const auto c1 = test::run("ssh_quick", channel, 1);
  const auto c2 = test::run("ssh_quick", channel, 2);
  EXPECT_GT(c1["particles"].get<int>(), 1024) << "too few grains to run on two threads";
  EXPECT_EQ(c1["state_sha256"], c2["state_sha256"]);
  EXPECT_NE(c1["state_sha256"], test::run("ssh_quick", {"time.duration=0.3"}, 1)["state_sha256"]);
}

} // namespace hf
