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
  // The grains fell from up to 70 mm and now form a bed. Its volume: 5000
  // grains of mean volume 4/3 pi R^3 (1 + p^2) = 4.356 mm^3 (R = 1 mm, radii
  // uniform in R (1 +- p), p = 0.2), 21.78 cm^3 over 40 x 30 mm, so a bed of
  // 18.15 mm / phi. No random packing is denser than phi = 0.66 (random close
  // packing 0.64, a little more with this spread of radii), so the highest
  // grain top is above 27.5 mm; the loosest (random loose packing, 0.55,
  // less near walls) with two diameters of roughness on top stays under 40.
  const double top = obs["packing_top_m"].get<double>();
  std::printf("settle_box: highest grain top %.2f mm\n", top * 1e3);
  EXPECT_GT(top, 0.0275);
  EXPECT_LT(top, 0.040);
  EXPECT_LT(obs["max_speed_m_per_s"].get<double>(), 1e-3);
}

} // namespace hf
