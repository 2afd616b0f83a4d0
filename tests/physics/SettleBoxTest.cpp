#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

namespace hf {

TEST(SettleBox, SettlesInsideTheBoxWithoutNaN) {
  const auto s = test::run("settle_box");
  const auto& obs = s["observables"];
  std::printf("settle_box: max speed %.3g m/s, kinetic energy %.3g J after %.3g s (%.1f s wall)\n",
              obs["max_speed_m_per_s"].get<double>(), obs["kinetic_energy_j"].get<double>(),
              s["simulated_time_s"].get<double>(), s["wall_seconds"].get<double>());
  EXPECT_EQ(s["particles"].get<int>(), 5000);
  EXPECT_LT(obs["max_speed_m_per_s"].get<double>(), 1e-3);
  EXPECT_EQ(obs["outside_box"].get<double>(), 0.0);
  EXPECT_EQ(obs["nonfinite"].get<double>(), 0.0);
  // The grains fell from up to 70 mm and now form a bed about 35 mm deep
  // (5000 grains of mean volume 4.4 mm^3 at packing fraction 0.6 in 40 x 30 mm).
  EXPECT_LT(obs["packing_top_m"].get<double>(), 0.040);
}

TEST(SettleBox, StateIsBitIdenticalForOneAndTwoThreads) {
  // 20,000 steps of the pour: contacts, walls, rebuilds and spatial sorts.
  const auto one = test::run("settle_box", {}, 1, 20000);
  const auto two = test::run("settle_box", {}, 2, 20000);
  EXPECT_EQ(one["threads"].get<int>(), 1);
  EXPECT_EQ(two["threads"].get<int>(), 2);
  EXPECT_GT(one["neighbor_rebuilds"].get<int>(), 10);
  EXPECT_EQ(one["state_sha256"], two["state_sha256"]);
}

} // namespace hf
