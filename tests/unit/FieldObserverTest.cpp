// The coarse-grained heap of FieldObserver on a hand-built channel whose
// answers are known: a flat slab of 16 lattice layers whose top 8 move at U,
// between side walls y = 0 and y = W, under gravity tilted by theta.
// - A_t is the slab's static part, 8 a x L (the interface at the velocity
//   step, found at U / 2);
// - phi = theta, the heap being flat;
// - after the front end turns gravity or moves the side wall, phi and the
//   packing fraction follow the channel as it is now, as HeapObserver does.
#include "observe/FieldObserver.hpp"
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

namespace hf {
namespace {

constexpr double R = 0.002, a = 2 * R; // radius and lattice spacing [m]
constexpr int NX = 40, NY = 5, NZ = 16, MOVING = 8;
constexpr double L = NX * a, W = NY * a; // channel [m]
constexpr double U = 1.0;                // speed of the top layers [m/s]
constexpr double theta_deg = 30;

double radians(double deg) {
  return deg * std::numbers::pi / 180;
}

std::unique_ptr<Simulation> channel(double gap = W) {
  ParticleStore grains;
  for (int i = 0; i < NX; ++i)
    for (int j = 0; j < NY; ++j)
      for (int k = 0; k < NZ; ++k) {
        ParticleInit p;
        p.position = Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
        p.velocity = Vec3(k >= NZ - MOVING ? U : 0.0, 0, 0);
        p.radius = R;
        p.density = 2500;
        grains.add(p);
      }
  return test::channel_simulation(std::move(grains), theta_deg, gap);
}

FieldParams params() {
  FieldParams p;
  p.length = L;
  p.width = W; // the scene's gap, as the observer was built
  p.tilt = radians(theta_deg);
  p.diameter = a;
  p.z_base = 0;
  p.kernel_width = 0.5 * a;
  p.dx = 0.5 * a;
  p.dz = 0.25 * a;
  p.static_speed = 0.5 * U / std::sqrt(p.g * p.diameter); // U / 2 [sqrt(g d)]
  p.fit_x_min = 0.2 * L;
  p.fit_x_max = 0.8 * L;
  p.z_top = 2.0 * NZ * a;
  return p;
}

TEST(FieldObserver, FlatSlabGivesItsStaticAreaAndTheTilt) {
  SeriesStore store;
  const FieldObserver fields(params(), store);
  const auto m = fields.measure(*channel());
  // The interface at the step, 8 a up, to within a tenth of a layer (as
  // HeapSurfaces.SlabWithAMovingTopHalf finds it).
  EXPECT_NEAR(m.area, (NZ - MOVING) * a * L, 0.1 * a * L);
  EXPECT_NEAR(m.phi_deg, theta_deg, 1e-6);
  EXPECT_NEAR(m.nu_bulk, std::numbers::pi / 6, 0.03); // simple cubic
}

// Turning gravity to 20 deg gives phi = 20 deg from the same grains; the side
// wall moved out to 2 W spreads the same mass over twice the gap, so the
// packing fraction halves while the surfaces stay where they are.
TEST(FieldObserver, FollowsTheTiltAndGapTheChannelHasNow) {
  SeriesStore store;
  const FieldObserver fields(params(), store); // built for W and theta = 30 deg
  auto sim = channel();
  const auto before = fields.measure(*sim);
  const double t = radians(20);
  sim->set_gravity(9.81 * Vec3(std::sin(t), 0, -std::cos(t)));
  EXPECT_NEAR(fields.measure(*sim).phi_deg, 20, 1e-6);
  const auto wider = fields.measure(*channel(2 * W));
  EXPECT_NEAR(wider.nu_bulk, 0.5 * before.nu_bulk, 1e-12 * before.nu_bulk);
  EXPECT_DOUBLE_EQ(wider.area, before.area);
}

} // namespace
} // namespace hf
