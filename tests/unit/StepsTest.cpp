// A simulated time as whole steps (core/Steps.hpp), and the observers'
// intervals made with it.
#include "core/Steps.hpp"
#include "app/ObserverFactory.hpp"
#include "scene/SceneSpec.hpp"
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace hf {
namespace {

TEST(Steps, RoundsToWholeStepsAtLeastOneAtMostTheLongestRun) {
  EXPECT_EQ(steps_in(0.02, 3.4e-5), 588);   // 588.2
  EXPECT_EQ(steps_in(0.0201, 3.4e-5), 591); // 591.2
  EXPECT_EQ(steps_in(1e-9, 1e-3), 1);
  EXPECT_EQ(steps_in(1e300, 1e-3), kMaxSteps);
  EXPECT_EQ(steps_in(std::numeric_limits<double>::infinity(), 1e-3), kMaxSteps);
  EXPECT_EQ(steps_in(std::numeric_limits<double>::quiet_NaN(), 1e-3), kMaxSteps);
}

// An observer interval far longer than any run observes once, not at every
// step: llround(1e300 / dt) gave INT64_MIN, and max(1, .) made it 1.
TEST(Steps, AnObserverIntervalLongerThanAnyRunIsNotEveryStep) {
  const SceneSpec spec = load_scene(test::scene_path("ssh_quick"),
                                    {"observe.heap.every_s=1e300", "observe.outflow.every_s=1e300",
                                     "observe.fields.every_s=1e300"});
  BuiltScene built = build(spec);
  SeriesStore series;
  const auto observers = make_observers(spec, *built.sim, series);
  ASSERT_EQ(observers.size(), 3u);
  for (const auto& o : observers)
    EXPECT_EQ(o->interval(), kMaxSteps) << o->name();
}

} // namespace
} // namespace hf
