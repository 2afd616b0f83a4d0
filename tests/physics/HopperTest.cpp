// The hopper, the outlet and the rough base (tests/scenes/good_channel.toml:
// a 100 x 20 mm channel at 30 deg fed at 20 particles/s/mm).
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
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

struct InsertionCheck {
  std::int64_t checked = 0; // new grains checked
  double worst_new = 0;     // largest overlap / radius of a new grain at insertion
  double worst_any = 0;     // largest overlap / smaller radius of any pair, any round
  bool finite = true;
};

// Steps `rounds` hopper actions at `rate` and checks every grain just inserted
// against every other grain, and every pair at the end of each round.
InsertionCheck check_insertions(const std::string& rate, int rounds) {
  auto built = test::build_scene(kChannel, {"hopper.rate_per_mm=" + rate});
  Simulation& sim = *built.sim;
  InsertionCheck c;
  std::int64_t first_new = 0;
  for (int round = 0; round < rounds; ++round) {
    sim.step(sim.boundary_every()); // ends with the hopper's insertion
    const ParticleStore& s = sim.particles();
    std::int64_t max_id = first_new;
    for (std::size_t i = 0; i < s.size(); ++i) {
      max_id = std::max(max_id, s.id[i] + 1);
      c.finite = c.finite && std::isfinite(s.x[i] + s.y[i] + s.z[i]);
      const bool fresh = s.id[i] >= first_new;
      c.checked += fresh;
      for (std::size_t j = 0; j < s.size(); ++j) {
        if (j == i) continue;
        const double d = std::sqrt((s.x[i] - s.x[j]) * (s.x[i] - s.x[j]) +
                                   (s.y[i] - s.y[j]) * (s.y[i] - s.y[j]) +
                                   (s.z[i] - s.z[j]) * (s.z[i] - s.z[j]));
        const double overlap = s.radius[i] + s.radius[j] - d;
        if (fresh) c.worst_new = std::max(c.worst_new, overlap / s.radius[i]);
        c.worst_any = std::max(c.worst_any, overlap / std::min(s.radius[i], s.radius[j]));
      }
    }
    first_new = max_id;
  }
  return c;
}

TEST(Hopper, NoInsertedGrainOverlapsAnotherByMoreThan1PercentOfItsRadius) {
  const auto c = check_insertions("80", 200);
  EXPECT_GT(c.checked, 300);
  EXPECT_LT(c.worst_new, 0.01);
}

// Hard case (issue 7): a box kept nearly full (2000 /s/mm, far more than fits)
// never gets a grain inserted into another, and overlaps stay bounded. The
// bound: a grain falling the box height (40 mm, v = 0.9 m/s) onto a wall-like
// contact, delta_max < v sqrt(m / k_n) = 0.9 * sqrt(8.4e-5 / 1e3) = 0.26 mm,
// 13 % of R = 2 mm.
TEST(Hopper, NearlyFullBoxNeverInsertsIntoAGrainAndOverlapsStayBounded) {
  const auto c = check_insertions("2000", 150);
  std::printf("nearly full hopper: %lld new grains, worst new overlap %.4f R, worst pair %.4f R\n",
              static_cast<long long>(c.checked), c.worst_new, c.worst_any);
  EXPECT_GT(c.checked, 300);
  EXPECT_LT(c.worst_new, 0.01);
  EXPECT_LT(c.worst_any, 0.13);
  EXPECT_TRUE(c.finite);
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

// m_out is the mass of the grains the outlet took: each grain that leaves
// between two looks is found by its id, and its mass computed from its
// radius and the material's density, 4/3 pi R^3 rho (rho = 2500 kg/m^3 in
// good_channel; the outlet is the only thing that removes grains). Q_out
// is m_out's change over each full interval of the outflow series.
TEST(Outlet, MassOutIsTheMassOfTheGrainsRemovedAndQOutItsRate) {
  auto built = test::build_scene(kChannel, {"hopper.rate_per_mm=40"});
  Simulation& sim = *built.sim;
  const auto free_grain_masses = [&] {
    std::map<std::int64_t, double> out;
    const ParticleStore& s = sim.particles();
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.state[i] == ParticleState::free)
        out[s.id[i]] = 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius[i], 3) * 2500.0;
    return out;
  };
  double expected = 0;
  auto before = free_grain_masses();
  for (int k = 0; k < 40; ++k) {
    sim.step(static_cast<std::int64_t>(0.025 / sim.dt()));
    const auto now = free_grain_masses();
    for (const auto& [id, m] : before)
      if (!now.count(id)) expected += m;
    before = now;
  }
  ASSERT_GT(expected, 0) << "grains must have reached the outlet";
  EXPECT_NEAR(counter(sim, "m_out_kg") / expected, 1.0, 1e-12);

  const std::string dir = "/tmp/hf_outlet_rate";
  const auto r = test::heapflow("run " + kChannel + ".toml --quiet --threads 1 --out " + dir +
                                " --set hopper.rate_per_mm=40 --set time.duration=1.0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto series = nlohmann::json::parse(test::slurp(dir + "/series.json"));
  const auto& m = series["m_out_kg"];
  const auto& q = series["q_out_kg_per_s"];
  ASSERT_GT(q["t_s"].size(), 5u);
  EXPECT_GT(m["value"].back().get<double>(), 0.0);
  std::size_t checked = 0;
  for (std::size_t k = 1; k < q["t_s"].size(); ++k) {
    // The two m_out samples that bound this Q_out sample.
    const double t1 = q["t_s"][k].get<double>(), t0 = q["t_s"][k - 1].get<double>();
    double m0 = -1, m1 = -1;
    for (std::size_t j = 0; j < m["t_s"].size(); ++j) {
      if (m["t_s"][j].get<double>() == t0) m0 = m["value"][j].get<double>();
      if (m["t_s"][j].get<double>() == t1) m1 = m["value"][j].get<double>();
    }
    ASSERT_GE(m0, 0) << "no m_out sample at t = " << t0;
    ASSERT_GE(m1, 0) << "no m_out sample at t = " << t1;
    EXPECT_NEAR(q["value"][k].get<double>(), (m1 - m0) / (t1 - t0), 1e-12) << "t = " << t1;
    ++checked;
  }
  EXPECT_GT(checked, 5u);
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

// A box that follows the pile (hopper.surface_gap). The channel is level,
// so the grains pile up under a box 4 mm above the base: 60 /s/mm x 20 mm x
// 1.2 s = 1440 grains of 3.4e-8 m^3 make 8.1e-5 m^3 of packing ~0.6 over a
// 100 x 20 mm floor, a bed of ~4 cm on average, higher under the box. A fixed
// box is buried and falls behind; the following one stands above the pile.
TEST(Hopper, ABoxThatFollowsThePileStaysAboveItAndKeepsUp) {
  const std::vector<std::string> level = {"gravity.tilt_deg=0",
                                          "hopper.rate_per_mm=60",
                                          "hopper.region_min=[0.0,0.0,0.004]",
                                          "hopper.region_max=[0.04,0.02,0.024]",
                                          "hopper.velocity=[0.0,0.0,-0.5]",
                                          "time.duration=1.2"};
  const auto fixed = test::run(kChannel, level);
  EXPECT_GT(fixed["observables"]["insertion_shortfall"].get<double>(), 100);

  std::vector<std::string> follow = level;
  follow.push_back("hopper.surface_gap=0.004");
  follow.push_back("hopper.max_rise=0.2");
  auto built = test::build_scene(kChannel, follow);
  Simulation& sim = *built.sim;
  sim.step(static_cast<std::int64_t>(1.2 / sim.dt()));
  EXPECT_EQ(counter(sim, "insertion_shortfall"), 0);
  const double bottom = 0.004 + counter(sim, "hopper_rise_m"); // the box's bottom [m]
  // The pile's top under the box, read directly: the highest slow grain.
  double top = 0;
  const ParticleStore& s = sim.particles();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double speed = std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    if (s.x[i] < 0.04 && speed < 0.1) top = std::max(top, s.z[i] + s.radius[i]);
  }
  std::printf("level channel: fixed box %g grains owed; following box %g owed, bottom %.4f m "
              "over a pile top of %.4f m\n",
              fixed["observables"]["insertion_shortfall"].get<double>(),
              counter(sim, "insertion_shortfall"), bottom, top);
  EXPECT_GT(top, 0.03) << "the pile must have grown past the fixed box's top";
  // Bottom = surface + gap, the surface a bin (d = 4 mm) or so under the top.
  EXPECT_GT(bottom, top - 0.004);
  EXPECT_LT(bottom, top + 0.004 + 0.004);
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
