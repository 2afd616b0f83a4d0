// A sphere launched sliding without spin on a frozen plane ends rolling
// without slipping at 5/7 of its initial speed: friction gives
// m dv = -F dt and I dw = F R dt with I = 2/5 m R^2, and rolling v = w R
// is reached when v0 - v = (2/5) v, i.e. v = 5/7 v0.
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

namespace hf {

class SlideToRoll : public ::testing::TestWithParam<std::string> {};

TEST_P(SlideToRoll, EndsRollingAtFiveSevenths) {
  const auto s = test::run("slide_to_roll", {"contact.tangential=" + GetParam()});
  const auto& obs = s["observables"];
  EXPECT_NEAR(obs["final_speed_ratio"].get<double>() / (5.0 / 7.0), 1.0, 0.01);
  EXPECT_LT(obs["final_slip_ratio"].get<double>(), 1e-3) << "still slipping";
}

TEST_P(SlideToRoll, StillSlidingBeforeTheRollingTime) {
  // At half of t = 2 v0 / (7 mu g) = 0.097 s it must still slip: this shows
  // the 5/7 above comes from friction acting over time, not from a shortcut.
  const auto s =
      test::run("slide_to_roll", {"contact.tangential=" + GetParam(), "time.duration=0.0485"});
  EXPECT_GT(s["observables"]["final_slip_ratio"].get<double>(), 0.2);
}

INSTANTIATE_TEST_SUITE_P(Laws, SlideToRoll,
                         ::testing::Values("linear_history", "linear_nohistory"));

} // namespace hf
