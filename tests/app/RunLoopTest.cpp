// The one run loop (src/app/RunLoop): triggers at the multiples of their
// periods and at the last step, however the steps are cut; and the front
// end's session, which steps through it, records the series `heapflow run`
// records.
#include "app/RunLoop.hpp"
#include "app/SteerSession.hpp"
#include "scene/Build.hpp"
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace hf {
namespace {

// The steps at which triggers of periods 3 and 5 fire in a loop whose last
// step is 17, stepped to `stops` in turn.
std::vector<std::vector<std::int64_t>> fired(const std::vector<std::int64_t>& stops) {
  BuiltScene b = build(load_scene(test::scene_path("binary_collision")));
  Simulation& sim = *b.sim;
  std::vector<std::vector<std::int64_t>> at(3);
  RunLoop loop(sim, 17);
  loop.every(3, [&] { at[0].push_back(sim.step_count()); });
  loop.every(5, [&] { at[1].push_back(sim.step_count()); });
  loop.at_each_stop([&] { at[2].push_back(sim.step_count()); });
  for (std::int64_t s : stops)
    loop.run_to(s);
  EXPECT_EQ(sim.step_count(), 17);
  EXPECT_TRUE(loop.finished());
  return at;
}

TEST(RunLoop, TriggersFireAtTheMultiplesOfTheirPeriodsAndAtTheLastStep) {
  const auto at = fired({100}); // past the last step: stops there
  EXPECT_EQ(at[0], (std::vector<std::int64_t>{3, 6, 9, 12, 15, 17}));
  EXPECT_EQ(at[1], (std::vector<std::int64_t>{5, 10, 15, 17}));
  // A stop wherever either is due, and nowhere else.
  EXPECT_EQ(at[2], (std::vector<std::int64_t>{3, 5, 6, 9, 10, 12, 15, 17}));
}

TEST(RunLoop, HowTheStepsAreCutChangesNoTrigger) {
  std::vector<std::int64_t> one_by_one;
  for (std::int64_t s = 1; s <= 17; ++s)
    one_by_one.push_back(s);
  const auto a = fired(one_by_one), b = fired({4, 11, 12, 17});
  const auto whole = fired({17});
  EXPECT_EQ(a[0], whole[0]);
  EXPECT_EQ(a[1], whole[1]);
  EXPECT_EQ(b[0], whole[0]);
  EXPECT_EQ(b[1], whole[1]);
  // Each stop asked for is a stop too.
  EXPECT_EQ(a[2].size(), 17u);
  EXPECT_EQ(b[2], (std::vector<std::int64_t>{3, 4, 5, 6, 9, 10, 11, 12, 15, 17}));
}

std::string channel() {
  return std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/good_channel.toml";
}

// Equal bit for bit, NaN (no value yet) matching NaN.
bool same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!(a[k] == b[k] || (std::isnan(a[k]) && std::isnan(b[k])))) return false;
  return true;
}

// series.json writes a NaN as null.
std::vector<double> numbers(const nlohmann::json& j) {
  std::vector<double> out;
  for (const auto& x : j)
    out.push_back(x.is_null() ? std::nan("") : x.get<double>());
  return out;
}

void expect_same_series(const SeriesStore& a, const SeriesStore& b) {
  ASSERT_EQ(a.series().size(), b.series().size());
  for (const auto& [name, s] : a.series()) {
    const auto it = b.series().find(name);
    ASSERT_NE(it, b.series().end()) << name;
    EXPECT_EQ(s.t, it->second.t) << name;
    EXPECT_TRUE(same(s.value, it->second.value)) << name;
  }
}

TEST(RunLoop, TheFrontEndRecordsTheSameSeriesStepByStepAndInOneGo) {
  constexpr int steps = 4700; // 4.5 observations (every 0.01 s, 1,043 steps)
  steer::Session by_step(channel()), in_one_go(channel());
  for (int k = 0; k < steps; ++k) {
    by_step.apply(steer::Step{1});
    by_step.advance();
  }
  in_one_go.apply(steer::Step{steps});
  in_one_go.advance();
  ASSERT_EQ(by_step.sim().step_count(), steps);
  ASSERT_EQ(in_one_go.sim().step_count(), steps);
  ASSERT_GE(by_step.series("heap_area_m2")->t.size(), 3u); // several observations
  expect_same_series(by_step.series(), in_one_go.series());
}

// `heapflow run --steps N` observes at the same steps as the front end, and
// once more at step N, its last, when N is no multiple of an interval.
TEST(RunLoop, TheFrontEndRecordsTheSeriesHeapflowRunRecords) {
  constexpr int steps = 4700; // 4.5 observations (every 0.01 s, 1,043 steps)
  const std::string dir = "/tmp/hf_run_loop_series";
  std::filesystem::remove_all(dir);
  const auto r = test::heapflow("run " + channel() + " --steps " + std::to_string(steps) +
                                " --quiet --threads 1 --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto run = nlohmann::json::parse(test::slurp(dir + "/series.json"));
  steer::Session session(channel());
  for (int k = 0; k < steps; k += 100) { // a frame's worth at a time
    session.apply(steer::Step{std::min(100, steps - k)});
    session.advance();
  }
  const double t_end = session.sim().time();
  ASSERT_EQ(run.size(), session.series().series().size());
  for (const auto& [name, s] : session.series().series()) {
    ASSERT_TRUE(run.contains(name)) << name;
    auto t = numbers(run[name]["t_s"]);
    auto v = numbers(run[name]["value"]);
    ASSERT_GE(t.size(), 3u) << name;
    if (t.size() == s.t.size() + 1) { // the run's last step
      EXPECT_EQ(t.back(), t_end) << name;
      t.pop_back();
      v.pop_back();
    }
    EXPECT_EQ(t, s.t) << name;
    EXPECT_TRUE(same(v, s.value)) << name;
  }
}

} // namespace
} // namespace hf
