// The heap measurements on a hand-built state whose answers are known: a
// static wedge with a flat top of known slope, and a flowing layer of known
// thickness above it.
#include "observe/HeapObserver.hpp"
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

namespace hf {
namespace {
constexpr double R = 0.001, d = 2 * R; // grain radius and diameter [m]
constexpr double L = 0.1, W = 0.01;    // channel [m]
constexpr double theta_deg = 30, slope_deg = 12;
constexpr int moving_slices = 4; // slices of the flowing layer per bin

double surface(double x) {
  return 0.03 - std::tan(slope_deg * std::numbers::pi / 180) * x;
}

HeapParams params() {
  HeapParams p;
  p.length = L;
  p.width = W;
  p.tilt = theta_deg * std::numbers::pi / 180;
  p.diameter = d;
  p.z_base = 0;
  p.static_speed = 0.1; // 0.1 sqrt(g d) = 0.014 m/s
  p.packing_fraction = 0.6;
  p.bin_width = 2 * d;
  p.slice = R;
  p.flow_fraction = 0.1;
  p.fit_x_min = 0.1 * L;
  p.fit_x_max = 0.9 * L;
  p.profile_height = 30 * d;
  return p;
}

// In each 4 mm bin a column of static grains whose top is exactly on the
// surface, then two moving grains (v_x = 1 m/s) in each of the next
// moving_slices slices. Returns the number of static grains.
int build_state(ParticleStore& s) {
  const int bins = static_cast<int>(L / (2 * d));
  int static_grains = 0;
  for (int b = 0; b < bins; ++b) {
    const double xc = (b + 0.5) * 2 * d, top = surface(xc);
    ParticleInit g;
    g.radius = R;
    g.density = 2500;
    // Column centres from R up to top - R, the last one placed exactly there.
    for (double z = R; z < top - R; z += 2 * R) {
      g.position = Vec3(xc, 0.005, z);
      s.add(g);
      ++static_grains;
    }
    g.position = Vec3(xc, 0.005, top - R);
    s.add(g);
    ++static_grains;
    // Slices are R thick from z = 0; the first one wholly above the top.
    const int k0 = static_cast<int>(std::ceil(top / R));
    g.velocity = Vec3(1.0, 0, 0);
    for (int k = k0; k < k0 + moving_slices; ++k)
      for (double y : {0.003, 0.007}) {
        g.position = Vec3(xc, y, (k + 0.5) * R);
        s.add(g);
      }
  }
  return static_grains;
}

// first_vx: the first (static) grain's v_x [m/s]. channel: with gravity at
// theta and side walls y = 0 and y = gap named as [channel] names them.
std::unique_ptr<Simulation> make(int& static_grains, double first_vx = 0, bool channel = false,
                                 double gap = W) {
  ParticleStore grains;
  static_grains = build_state(grains);
  grains.vx[0] = first_vx;
  return test::channel_simulation(std::move(grains), theta_deg, channel ? gap : 0.0);
}
} // namespace

TEST(HeapObserver, RecoversTheWedgeAngleAreaAndFlowHeight) {
  int n_static = 0;
  auto sim = make(n_static);
  SeriesStore store;
  HeapObserver heap(params(), store);
  const auto m = heap.measure(*sim);
  EXPECT_EQ(m.static_grains, n_static);
  // A_t = N (4/3 pi R^3) / (0.6 W).
  const double v = 4.0 / 3.0 * std::numbers::pi * R * R * R;
  EXPECT_NEAR(m.area_count, n_static * v / (0.6 * W), 1e-12);
  // The top is exactly on the line: phi = theta + 12 deg, no residual.
  EXPECT_NEAR(m.phi_deg, theta_deg + slope_deg, 1e-9);
  EXPECT_LT(m.residual, 1e-12);
  // Thickness profile: the sum over bins of surface(x_c) x bin width.
  double profile = 0;
  for (int b = 0; b < static_cast<int>(L / (2 * d)); ++b)
    profile += surface((b + 0.5) * 2 * d) * 2 * d;
  EXPECT_NEAR(m.area_profile, profile, 1e-12);
  // Four slices of R move at 1 m/s above a static heap: h = 4 R in every bin.
  EXPECT_NEAR(m.flow_height, moving_slices * R, 1e-12);
  for (double h : m.h)
    EXPECT_NEAR(h, moving_slices * R, 1e-12);
}

// After the front end turns gravity or moves the side wall, A_t and phi
// follow the channel as it is, not the scene's first W and theta: the same
// grains give phi = theta_now + 12 deg and A_t = N v / (0.6 W_now).
TEST(HeapObserver, FollowsTheTiltAndGapTheChannelHasNow) {
  int n_static = 0;
  SeriesStore store;
  HeapObserver heap(params(), store); // the scene's W = 10 mm, theta = 30 deg
  const double v = 4.0 / 3.0 * std::numbers::pi * R * R * R;
  auto sim = make(n_static, 0, true);
  EXPECT_NEAR(heap.measure(*sim).phi_deg, theta_deg + slope_deg, 1e-9);
  const double t = 20 * std::numbers::pi / 180;
  sim->set_gravity(9.81 * Vec3(std::sin(t), 0, -std::cos(t)));
  EXPECT_NEAR(heap.measure(*sim).phi_deg, 20 + slope_deg, 1e-9);
  auto wider = make(n_static, 0, true, 0.015); // the side wall moved to 15 mm
  EXPECT_NEAR(heap.measure(*wider).area_count, n_static * v / (0.6 * 0.015), 1e-12);
}

TEST(HeapObserver, AThresholdAboveTheFlowSpeedCountsEverythingStatic) {
  int n_static = 0;
  auto sim = make(n_static);
  SeriesStore store;
  HeapParams p = params();
  p.static_speed = 10.0; // 10 sqrt(g d) = 1.4 m/s > 1 m/s
  const auto m = HeapObserver(p, store).measure(*sim);
  EXPECT_EQ(m.static_grains, static_cast<double>(sim->particles().size()));
  EXPECT_GT(m.static_grains, n_static);
}

} // namespace hf

namespace hf {
// static_samples = 3: a grain counts once it has been slow at 3 observations
// in a row; one fast observation resets it.
TEST(HeapObserver, StaticSamplesNeedConsecutiveSlowObservations) {
  int n_static = 0;
  auto sim = make(n_static);
  auto moved = make(n_static, 1.0); // the same state with grain 0 moving at 1 m/s
  SeriesStore store;
  HeapParams p = params();
  p.static_samples = 3;
  HeapObserver heap(p, store);
  auto count = [&] { return store.series().at("static_grains").value.back(); };
  heap.observe(*sim);
  EXPECT_EQ(count(), 0);
  heap.observe(*sim);
  EXPECT_EQ(count(), 0);
  heap.observe(*sim);
  EXPECT_EQ(count(), n_static);
  // Grain 0 moves for one observation: it drops out and needs 3 more.
  heap.observe(*moved);
  EXPECT_EQ(count(), n_static - 1);
  heap.observe(*sim);
  heap.observe(*sim);
  EXPECT_EQ(count(), n_static - 1);
  heap.observe(*sim);
  EXPECT_EQ(count(), n_static);
  // The streaks survive a checkpoint.
  std::stringstream state;
  heap.write_state(state);
  SeriesStore store2;
  HeapObserver again(p, store2);
  again.read_state(state);
  again.observe(*sim);
  EXPECT_EQ(store2.series().at("static_grains").value.back(), n_static);
}

// release_speed = 0.3 (hysteresis): a grain of the heap shaken to 0.02 m/s
// (between 0.1 and 0.3 sqrt(g d) = 0.014 and 0.042 m/s) stays in it; at
// 0.05 m/s it leaves, and it must be slow static_samples times to come back.
// A grain that is not yet in the heap is not kept by the release speed.
TEST(HeapObserver, ReleaseSpeedKeepsShakenGrainsOfTheHeap) {
  int n_static = 0;
  auto sim = make(n_static);
  auto shaken = make(n_static, 0.02);
  auto entrained = make(n_static, 0.05);
  SeriesStore store;
  HeapParams p = params();
  p.static_samples = 2;
  p.release_speed = 0.3;
  HeapObserver heap(p, store);
  auto count = [&] { return store.series().at("static_grains").value.back(); };
  heap.observe(*shaken); // grain 0 never slow yet: not kept
  EXPECT_EQ(count(), 0);
  heap.observe(*sim);
  heap.observe(*sim);
  EXPECT_EQ(count(), n_static);
  heap.observe(*shaken);
  EXPECT_EQ(count(), n_static);
  heap.observe(*shaken);
  EXPECT_EQ(count(), n_static);
  heap.observe(*entrained);
  EXPECT_EQ(count(), n_static - 1);
  heap.observe(*shaken);
  EXPECT_EQ(count(), n_static - 1);
  heap.observe(*sim);
  EXPECT_EQ(count(), n_static - 1);
  heap.observe(*sim);
  EXPECT_EQ(count(), n_static);
  // Without hysteresis the shaken grain drops out at once.
  SeriesStore plain_store;
  HeapParams plain = params();
  plain.static_samples = 2;
  HeapObserver no_hysteresis(plain, plain_store);
  no_hysteresis.observe(*sim);
  no_hysteresis.observe(*sim);
  no_hysteresis.observe(*shaken);
  EXPECT_EQ(plain_store.series().at("static_grains").value.back(), n_static - 1);
}
} // namespace hf
