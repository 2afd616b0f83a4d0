#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

namespace hf {

TEST(SettleBox, SettlesInsideTheBoxWithoutNaNBelow1mmPerSecond) {
  const auto s = test::run("settle_box");
  const auto& obs = s["observables"];
  std::printf("settle_box: max speed %.3g m/s, kinetic energy %.3g J after %.3g s (%.1f s wall)\n",
              obs["max_speed_m_per_s"].get<double>(), obs["kinetic_energy_j"].get<double>(),
              s["simulated_time_s"].get<double>(), s["wall_seconds"].get<double>());
  EXPECT_EQ(s["particles"].get<int>(), 5000);
  EXPECT_EQ(obs["outside_box"].get<double>(), 0.0);
  EXPECT_EQ(obs["nonfinite"].get<double>(), 0.0);
  // The grains fell from up to 70 mm and now form a bed about 35 mm deep
  // (5000 grains of mean volume 4.4 mm^3 at packing fraction 0.6 in 40 x 30 mm).
  EXPECT_LT(obs["packing_top_m"].get<double>(), 0.040);
  EXPECT_LT(obs["max_speed_m_per_s"].get<double>(), 1e-3);
}

} // namespace hf
