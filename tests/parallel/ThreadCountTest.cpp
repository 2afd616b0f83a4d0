#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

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

} // namespace hf
