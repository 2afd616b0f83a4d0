// Rolling resistance against analytic values: the stop of a rolling sphere
// (scenes/rolling_resistance.toml): a = -(5/7) mu_r g, so it stops at
// t = 7 v0 / (5 mu_r g) after s = 7 v0^2 / (10 mu_r g); a sphere on a slope
// (scenes/rolling_on_slope.toml) held, creeping, or rolling down.
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace hf {
namespace {
constexpr double v0 = 0.07, mu_r = 0.1, g = 9.81;

double speed(const ParticleStore& s) {
  return std::hypot(s.vx[0], s.vy[0], s.vz[0]);
}
} // namespace

static void stops_at_the_analytic_time_and_distance(const std::vector<std::string>& sets) {
  auto built = test::build_scene("rolling_resistance", sets);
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

TEST(RollingResistance, RollingSphereStopsAtTheAnalyticTimeAndDistance) {
  stops_at_the_analytic_time_and_distance({});
}

TEST(RollingResistance, SpringDashpotStopsTheRollingSphereAtTheAnalyticTimeAndDistance) {
  // Its spring reaches the cap mu_r R F_n within 1e-7 s; then it is the constant torque.
  stops_at_the_analytic_time_and_distance({"contact.rolling=spring_dashpot"});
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

// The sphere on a slope tan(theta) = mu_r / 2 (scenes/rolling_on_slope.toml).
constexpr double kTanSlope = 0.05;
static double slope_mass() {
  return 2500.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(5e-4, 3);
} // [kg]
static double slope_pull() {
  return slope_mass() * g * std::sin(std::atan(kTanSlope));
} // m g sin [N]

TEST(RollingResistance, SpringDashpotHoldsASphereOnASlopeGentlerThanMuR) {
  // Static: the centre moves down the slope by F/k_r' + F/k_t with k_r' =
  // 2.25 k_n mu_r^2 (the rolling spring k_r = 2.25 k_n mu_r^2 R^2 turned by
  // F R, times R) and k_t = 2/7 k_n, and stays there: no creep, whatever dt.
  const double k_n = 1e4;
  const double expected = slope_pull() * (1 / (2.25 * k_n * mu_r * mu_r) + 1 / (2.0 / 7.0 * k_n));
  for (const char* spc : {"50", "100"}) {
    auto built =
        test::build_scene("rolling_on_slope", {std::string("time.steps_per_collision=") + spc});
    Simulation& sim = *built.sim;
    const double x0 = sim.particles().x[0];
    sim.step(static_cast<std::int64_t>(0.1 / sim.dt()));
    const double held = sim.particles().x[0] - x0;
    sim.step(static_cast<std::int64_t>(0.1 / sim.dt()));
    const double later = sim.particles().x[0] - x0;
    std::printf("t_c/dt = %s: moved %.6g m at 0.1 s, %.6g m at 0.2 s (analytic %.6g m)\n", spc,
                held, later, expected);
    EXPECT_NEAR(held / expected, 1.0, 1e-3);
    EXPECT_LT(std::fabs(later - held), 1e-6 * expected) << "it creeps";
    EXPECT_LT(std::fabs(sim.particles().wy[0]), 1e-9);
  }
}

TEST(RollingResistance, ConstantTorqueCreepsOnASlopeGentlerThanMuR) {
  // The capped constant torque stops w within a step but cannot hold the
  // weight's torque T = F R: each step T turns the sphere by T dt / I before
  // the cap cancels it, so it creeps at w = T dt / I (I = 2/5 m R^2), half as
  // fast at half the step. A known limit of the model (docs/scene-format.md).
  for (const char* spc : {"50", "100"}) {
    auto built =
        test::build_scene("rolling_on_slope", {"contact.rolling=constant_torque",
                                               std::string("time.steps_per_collision=") + spc});
    Simulation& sim = *built.sim;
    sim.step(static_cast<std::int64_t>(0.05 / sim.dt()));
    const double creep = slope_pull() * 5e-4 * sim.dt() / (0.4 * slope_mass() * 25e-8); // [rad/s]
    std::printf("t_c/dt = %s: w = %.6g rad/s (T dt / I = %.6g)\n", spc, sim.particles().wy[0],
                creep);
    EXPECT_NEAR(sim.particles().wy[0] / creep, 1.0, 1e-3);
  }
}

TEST(RollingResistance, BothRollDownASlopeSteeperThanMuR) {
  // tan(theta) = 2 mu_r: rolling without slipping against the full torque
  // mu_r R F_n, a = (5/7) g (sin(theta) - mu_r cos(theta)).
  const double theta = std::atan(2 * mu_r);
  const std::string gravity = "gravity.vector=[" + std::to_string(g * std::sin(theta)) + ", 0.0, " +
                              std::to_string(-g * std::cos(theta)) + "]";
  const double a = 5.0 / 7.0 * g * (std::sin(theta) - mu_r * std::cos(theta)); // [m/s^2]
  for (const char* model : {"constant_torque", "spring_dashpot"}) {
    auto built =
        test::build_scene("rolling_on_slope", {gravity, std::string("contact.rolling=") + model});
    Simulation& sim = *built.sim;
    const std::int64_t steps = static_cast<std::int64_t>(0.05 / sim.dt());
    sim.step(steps);
    const double v1 = sim.particles().vx[0], t1 = sim.time();
    sim.step(steps);
    const double measured = (sim.particles().vx[0] - v1) / (sim.time() - t1);
    std::printf("%s: a = %.6g m/s^2 (analytic %.6g)\n", model, measured, a);
    EXPECT_NEAR(measured / a, 1.0, 1e-3);
  }
}

} // namespace hf
