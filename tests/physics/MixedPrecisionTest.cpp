// The pair law in float ([numerics] precision = "mixed", docs/precision.md)
// on the binary collision of scenes/binary_collision.toml (Hooke, e = 0.4):
// e and t_c within float rounding of double's, and so within the double
// law's own distance from the analytic values at that time step.
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace hf {

TEST(MixedPrecision, BinaryCollisionKeepsEAndContactTimeWithinFloatRoundingOfDouble) {
  // Each step's force is within a few roundings u = 2^-24 of double's; the
  // rebound velocity is the sum of the contact's impulses, so e's relative
  // error stays within about ten u however many steps the contact takes
  // (docs/precision.md). Allowed: 20 u.
  constexpr double u = 0x1p-24;
  for (int ratio : {50, 200}) {
    const std::string dt = "time.steps_per_collision=" + std::to_string(ratio);
    const auto d = test::run("binary_collision", {dt})["observables"];
    const auto m = test::run("binary_collision", {dt, "numerics.precision=mixed"})["observables"];
    const double e_d = d["restitution"].get<double>(), e_m = m["restitution"].get<double>();
    const double t_d = d["contact_duration_s"].get<double>(),
                 t_m = m["contact_duration_s"].get<double>();
    std::printf("t_c/dt = %d: e %.9g (double %.9g), t_c %.9g s (double %.9g s)\n", ratio, e_m, e_d,
                t_m, t_d);
    EXPECT_NEAR(e_m / e_d, 1.0, 20 * u) << ratio;
    EXPECT_NEAR(t_m / t_d, 1.0, 20 * u) << ratio;
    EXPECT_NE(e_m, e_d) << "the precision was not switched";
    // The analytic e = 0.4 and t_c = 2.6475e-5 s, within the double law's
    // error at this step (2.5 % and 0.9 % at t_c/dt = 50; docs/accuracy.md).
    EXPECT_NEAR(e_m, 0.4, 0.03 * 0.4 * 50.0 / ratio) << ratio;
    EXPECT_NEAR(t_m, 2.6475e-5, 0.01 * 2.6475e-5 * 50.0 / ratio) << ratio;
  }
}

} // namespace hf
