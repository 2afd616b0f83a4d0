// The hopper, the outlet and the rough base (tests/scenes/good_channel.toml:
// a 100 x 20 mm channel at 30 deg fed at 20 particles/s/mm).
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace hf {
namespace {
const std::string kChannel = std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/good_channel";

double counter(const Simulation& sim, const std::string& name) {
  for (const auto& [k, v] : sim.boundary_counters())
    if (k == name) return v;
  ADD_FAILURE() << "no counter " << name;
  return 0;
}
} // namespace

TEST(Hopper, InsertsRateTimesWidthTimesTimeWithin2Percent) {
  // Q_in W t = 40 /s/mm x 20 mm x 1 s = 800 grains.
  const auto s = test::run(kChannel, {"hopper.rate_per_mm=40", "time.duration=1.0"});
  const auto& obs = s["observables"];
  const double expected = 40.0 * 20.0 * s["simulated_time_s"].get<double>();
  EXPECT_NEAR(obs["inserted"].get<double>() / expected, 1.0, 0.02);
  EXPECT_EQ(obs["insertion_shortfall"].get<double>(), 0.0);
}

TEST(Hopper, MassRateGivesTheSameGrainRate) {
  // 40 /s/mm = 4e4 /s/m times the mean mass 4/3 pi R^3 (1 + p^2) rho.
  const double mean_mass = 4.0 / 3.0 * std::numbers::pi * 8e-9 * (1 + 0.04) * 2500.0;
  std::string scene = test::slurp(kChannel + ".toml");
  const std::string by_count = "rate_per_mm = 20.0";
  ASSERT_NE(scene.find(by_count), std::string::npos);
  scene.replace(scene.find(by_count), by_count.size(),
                "mass_rate_per_m = " + std::to_string(4e4 * mean_mass));
  const std::string path = "/tmp/hf_hopper_mass_rate";
  std::ofstream(path + ".toml") << scene;
  const auto s = test::run(path, {"time.duration=1.0"});
  const double expected = 800.0 * s["simulated_time_s"].get<double>();
  EXPECT_NEAR(s["observables"]["inserted"].get<double>() / expected, 1.0, 0.02);
}

TEST(Hopper, NoInsertedGrainOverlapsAnotherByMoreThan1PercentOfItsRadius) {
  auto built = test::build_scene(kChannel, {"hopper.rate_per_mm=80"});
  Simulation& sim = *built.sim;
  std::int64_t checked = 0;
  double worst = 0; // overlap / radius of the new grain
  std::int64_t first_new = 0;
  for (int round = 0; round < 200; ++round) {
    sim.step(sim.boundary_every()); // ends with the hopper's insertion
    const ParticleStore& s = sim.particles();
    std::int64_t max_id = first_new;
    for (std::size_t i = 0; i < s.size(); ++i) {
      max_id = std::max(max_id, s.id[i] + 1);
      if (s.id[i] < first_new) continue;
      ++checked;
      for (std::size_t j = 0; j < s.size(); ++j) {
        if (j == i) continue;
        const double d = std::sqrt((s.x[i] - s.x[j]) * (s.x[i] - s.x[j]) +
                                   (s.y[i] - s.y[j]) * (s.y[i] - s.y[j]) +
                                   (s.z[i] - s.z[j]) * (s.z[i] - s.z[j]));
        worst = std::max(worst, (s.radius[i] + s.radius[j] - d) / s.radius[i]);
      }
    }
    first_new = max_id;
  }
  EXPECT_GT(checked, 300);
  EXPECT_LT(worst, 0.01);
}

TEST(Hopper, InsertedEqualsPresentPlusRemovedExactly) {
  auto built = test::build_scene(kChannel, {"hopper.rate_per_mm=40"});
  Simulation& sim = *built.sim;
  for (int k = 0; k < 10; ++k) {
    sim.step(static_cast<std::int64_t>(0.1 / sim.dt()));
    const double present = static_cast<double>(sim.particles().count_free());
    EXPECT_EQ(counter(sim, "inserted"), present + counter(sim, "removed")) << "t = " << sim.time();
  }
  EXPECT_GT(counter(sim, "removed"), 50) << "grains must have reached the outlet";
}

TEST(Hopper, SaysSoWhenItCannotKeepUp) {
  // 2000 /s/mm into a 40 x 20 x 40 mm box: far more than fits.
  const auto r = test::heapflow("run " + kChannel +
                                ".toml --out /tmp/hf_hopper_full --set hopper.rate_per_mm=2000 "
                                "--set time.duration=0.3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("hopper: cannot keep up"), std::string::npos) << r.err;
  const auto s = test::run(kChannel, {"hopper.rate_per_mm=2000", "time.duration=0.3"});
  EXPECT_GT(s["observables"]["insertion_shortfall"].get<double>(), 100);
}

TEST(RoughBase, CoversTheAskedFractionWithoutOverlapInProjection) {
  auto built = test::build_scene(kChannel);
  const ParticleStore& s = built.sim->particles();
  double area = 0;
  std::size_t frozen = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.state[i] != ParticleState::frozen) continue;
    ++frozen;
    area += std::numbers::pi * s.radius[i] * s.radius[i];
    for (std::size_t j = i + 1; j < s.size(); ++j)
      EXPECT_GE(std::hypot(s.x[i] - s.x[j], s.y[i] - s.y[j]), s.radius[i] + s.radius[j]);
    EXPECT_GE(s.y[i], s.radius[i]);
    EXPECT_LE(s.y[i], 0.02 - s.radius[i]);
  }
  // Base length L + 4 R = 0.108 m, width 0.02 m, coverage 0.4; one grain
  // (pi R^2 = 1.26e-5 m^2) past the target at most.
  const double target = 0.4 * 0.108 * 0.02;
  EXPECT_GE(area, target);
  EXPECT_LT(area, target + std::numbers::pi * 0.002 * 0.002 + 1e-12);
  EXPECT_GT(frozen, 50u);
}

} // namespace hf
