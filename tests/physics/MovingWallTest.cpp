// A wall moved by Simulation::move_wall (the front end's wall gap) acts on
// grains through the contact law, with the grain's velocity taken relative to
// the wall.
//
// - Analytic: a wall of infinite mass at speed V hits a grain at rest; the
//   linear spring-dashpot returns the relative velocity times e, so the grain
//   leaves at (1 + e) V (in the wall's frame it is a grain hitting a wall at
//   rest at -V).
// - A wall that narrows a gap full of grains at a bounded speed pushes them
//   and never passes through them; it stops exactly at its target.
#include "contact/Registry.hpp"
#include "contact/Restitution.hpp"
#include "sim/Simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace hf {
namespace {
constexpr double pi = std::numbers::pi;

TEST(MovingWall, GrainLeavesAnApproachingWallAtOnePlusETimesItsSpeed) {
  constexpr double R = 5e-4, rho = 2500, k_n = 1e3, e = 0.5, V = 0.1; // SI
  const double m = rho * 4.0 / 3.0 * pi * R * R * R;
  const double zeta = damping_ratio_from_restitution(e);
  const double t_c = pi / std::sqrt(k_n / m * (1 - zeta * zeta)); // [s], m* = m for a wall
  SimulationSetup setup;
  ParticleInit g;
  g.radius = R;
  g.density = rho;
  setup.particles.add(g);  // at the origin, at rest
  const double gap = 1e-4; // [m] between the grain's surface and the wall
  setup.walls.push_back(Plane{Vec3(0, R + gap, 0), Vec3(0, -1, 0), Vec3(0, 0, 0), "y_high"});
  setup.dt = t_c / 1000;
  setup.skin = 0.2 * R;
  ContactInputs in = contact_defaults();
  in.set("k_n", k_n);
  in.set("restitution", restitution_from_damping_ratio(zeta));
  setup.contact = make_contact_pass(ContactChoice{}, in, false, true);
  Simulation sim(std::move(setup));
  sim.move_wall(0, Vec3(0, -0.05, 0), V); // far beyond: still moving at the end
  // The wall reaches the grain after gap / V, the contact lasts t_c.
  const auto steps = static_cast<std::int64_t>((gap / V + 3 * t_c) / sim.dt());
  sim.step(steps);
  ASSERT_TRUE(sim.walls_moving());
  const double vy = sim.particles().vy[0];
  EXPECT_NEAR(vy, -(1 + e) * V, 0.005 * (1 + e) * V);
  // The wall moved V per second, in steps of V dt.
  EXPECT_NEAR(sim.walls()[0].point.y(), R + gap - V * sim.time(), V * sim.dt());
  EXPECT_NEAR(sim.walls()[0].velocity.y(), -V, 1e-12);
}

// 240 grains (R = 0.9 to 0.98 mm) in loose layers of 4 x 6 between walls
// 12 mm apart, under gravity; the y_high wall moves in to 8.5 mm at 0.05 m/s,
// where 4 grains still fit across (at 6 mm they cannot, and the wall then
// squeezes the whole jammed bed: 22 % of R measured, as a kinematic wall must). Every grain stays
// between the walls: its surface at most 5 % of R beyond either wall. The
// weight of the grains the wall pushes, m g N ~ 2.5e-3 N, gives an overlap of
// 2.5e-6 m = 0.25 % of R at k_n = 1e3 N/m; 5 % leaves room for the dynamic
// part, and a wall that passed through a grain would overlap it by R or more.
TEST(MovingWall, NarrowingGapPushesGrainsAndNeverPassesThroughThem) {
  constexpr double R = 1e-3, rho = 2500, W = 12e-3, W_new = 8.5e-3, V = 0.05; // SI
  SimulationSetup setup;
  ParticleInit g;
  g.radius = R;
  g.density = rho;
  for (int k = 0; k < 10; ++k)                           // layers in z
    for (int j = 0; j < 4; ++j)                          // across the gap
      for (int i = 0; i < 6; ++i) {                      // along x
        g.radius = R * (0.9 + 0.02 * ((i + j + k) % 5)); // mildly polydisperse
        g.position = Vec3(1.5e-3 + 2.5e-3 * i, 1.5e-3 + 3e-3 * j, 1.2e-3 + 2.4e-3 * k);
        setup.particles.add(g);
      }
  setup.walls.push_back(Plane{Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(0, 0, 0), "floor"});
  setup.walls.push_back(Plane{Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 0), "y_low"});
  setup.walls.push_back(Plane{Vec3(0, W, 0), Vec3(0, -1, 0), Vec3(0, 0, 0), "y_high"});
  setup.walls.push_back(Plane{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0), "x_low"});
  setup.walls.push_back(Plane{Vec3(16e-3, 0, 0), Vec3(-1, 0, 0), Vec3(0, 0, 0), "x_high"});
  setup.gravity = Vec3(0, 0, -9.81);
  ContactInputs in = contact_defaults(); // k_t = 2/7 k_n
  in.set("k_n", 1e3);
  in.set("restitution", 0.4);
  in.set("mu", 0.5);
  ContactChoice choice;
  choice.tangential = "linear_history";
  const double m = rho * 4.0 / 3.0 * pi * R * R * R;
  setup.dt = pi * std::sqrt(0.5 * m / in["k_n"]) / 50; // t_c / 50 of a pair
  setup.skin = 0.2 * R;
  setup.contact = make_contact_pass(choice, in, false, true);
  Simulation sim(std::move(setup));
  sim.step(static_cast<std::int64_t>(0.1 / sim.dt())); // let them fall and settle a little
  sim.move_wall(2, Vec3(0, W_new, 0), V);
  double worst_out = 0; // largest protrusion of a grain through a side wall [m]
  const auto check = [&] {
    const ParticleStore& s = sim.particles();
    const double wall = sim.walls()[2].point.y();
    for (std::size_t i = 0; i < s.size(); ++i) {
      worst_out = std::max(worst_out, s.y[i] + s.radius[i] - wall);
      worst_out = std::max(worst_out, s.radius[i] - s.y[i]);
      ASSERT_TRUE(std::isfinite(s.y[i]));
    }
  };
  const auto chunk = static_cast<std::int64_t>(0.005 / sim.dt());
  double t_moving = 0;
  while (sim.walls_moving() && t_moving < 1.0) {
    sim.step(chunk);
    t_moving += chunk * sim.dt();
    check();
  }
  EXPECT_FALSE(sim.walls_moving());
  EXPECT_DOUBLE_EQ(sim.walls()[2].point.y(), W_new);
  EXPECT_DOUBLE_EQ(sim.walls()[2].velocity.y(), 0.0);
  // It took (W - W_new) / V = 0.07 s, to within a chunk.
  EXPECT_NEAR(t_moving, (W - W_new) / V, 0.0051);
  sim.step(static_cast<std::int64_t>(0.1 / sim.dt())); // and after it stopped
  check();
  EXPECT_LT(worst_out, 0.05 * R);
  RecordProperty("worst_protrusion_m", std::to_string(worst_out));
  // The grains were pushed: none of them is left where the wall went.
  const ParticleStore& s = sim.particles();
  for (std::size_t i = 0; i < s.size(); ++i)
    EXPECT_LT(s.y[i], W_new);
}

} // namespace
} // namespace hf
