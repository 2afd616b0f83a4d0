// Constant-torque rolling resistance against the analytic stop of a rolling
// sphere (scenes/rolling_resistance.toml): a = -(5/7) mu_r g, so it stops at
// t = 7 v0 / (5 mu_r g) after s = 7 v0^2 / (10 mu_r g).
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace hf {
namespace {
constexpr double v0 = 0.07, mu_r = 0.1, g = 9.81;

double speed(const ParticleStore& s) {
  return std::hypot(s.vx[0], s.vy[0], s.vz[0]);
}
} // namespace

TEST(RollingResistance, RollingSphereStopsAtTheAnalyticTimeAndDistance) {
  auto built = test::build_scene("rolling_resistance");
  Simulation& sim = *built.sim;
  const double x0 = sim.particles().x[0];
  double t_stop = -1;
  while (sim.time() < 0.15 && t_stop < 0) {
    sim.step();
    if (speed(sim.particles()) < 1e-4 * v0) t_stop = sim.time();
  }
  ASSERT_GT(t_stop, 0) << "never stopped";
  const double travel = sim.particles().x[0] - x0;
  std::printf("stop time %.5g s (analytic %.5g), travel %.5g m (analytic %.5g)\n", t_stop,
              7 * v0 / (5 * mu_r * g), travel, 7 * v0 * v0 / (10 * mu_r * g));
  EXPECT_NEAR(t_stop / (7 * v0 / (5 * mu_r * g)), 1.0, 0.01);
  EXPECT_NEAR(travel / (7 * v0 * v0 / (10 * mu_r * g)), 1.0, 0.01);
}

TEST(RollingResistance, StoppedSphereStaysAtRest) {
  // The torque is capped so that it cannot reverse the spin within a step.
  auto built = test::build_scene("rolling_resistance");
  Simulation& sim = *built.sim;
  sim.step(static_cast<std::int64_t>(0.12 / sim.dt()));
  const double x_stopped = sim.particles().x[0];
  sim.step(static_cast<std::int64_t>(0.03 / sim.dt()));
  EXPECT_LT(speed(sim.particles()), 1e-6);
  EXPECT_LT(std::fabs(sim.particles().wy[0]), 1e-3);
  EXPECT_LT(std::fabs(sim.particles().x[0] - x_stopped), 1e-9);
}

TEST(RollingResistance, WithoutItTheSphereKeepsRolling) {
  // The same scene with rolling = "none": pure rolling dissipates nothing.
  auto built = test::build_scene("rolling_resistance", {"contact.rolling=none"});
  Simulation& sim = *built.sim;
  sim.step(static_cast<std::int64_t>(0.15 / sim.dt()));
  EXPECT_NEAR(speed(sim.particles()) / v0, 1.0, 1e-3);
}

} // namespace hf
