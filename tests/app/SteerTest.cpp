// The front end's command layer (src/app/SteerSession, SteerScript) without
// a window: every widget and script line goes through Session::apply.
#include "app/SteerScript.hpp"
#include "boundary/Hopper.hpp"
#include "core/Error.hpp"
#include "support/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace hf::steer {
namespace {

// tests/scenes/good_channel.toml: L = 0.1 m, W = 0.02 m, Q_in = 20 /s/mm,
// theta = 30 deg, hopper radius 2 mm +- 20 %.
std::string scene() {
  return std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/good_channel.toml";
}

const Hopper& hopper(const Session& s) {
  for (const auto& b : s.sim().boundaries())
    if (const auto* h = dynamic_cast<const Hopper*>(b.get())) return *h;
  throw std::runtime_error("no hopper");
}

TEST(Steer, StartsAtTheScenesValuesWithLimitsFromIt) {
  Session s(scene());
  EXPECT_DOUBLE_EQ(s.hopper_rate(), 20.0);
  EXPECT_DOUBLE_EQ(s.wall_gap(), 0.02);
  EXPECT_NEAR(s.tilt_deg(), 30.0, 1e-12);
  EXPECT_FALSE(s.running());
  EXPECT_DOUBLE_EQ(s.limits().rate_max, 80.0);
  EXPECT_DOUBLE_EQ(s.limits().gap_max, 0.02);
  EXPECT_NEAR(s.limits().gap_min, 2 * 2 * 0.0024, 1e-12); // two largest diameters
}

TEST(Steer, HopperRateReachesTheHopperPerMmOfTheGap) {
  Session s(scene());
  s.apply(SetHopperRate{50});
  EXPECT_DOUBLE_EQ(s.hopper_rate(), 50.0);
  EXPECT_DOUBLE_EQ(hopper(s).params().rate, 50.0 * 20.0); // 20 mm of gap [particles/s]
  try {
    s.apply(SetHopperRate{81});
    FAIL() << "81 /s/mm was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("allowed 0 to 80"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(s.hopper_rate(), 50.0); // unchanged by the refused command
}

TEST(Steer, WallGapMovesTheSideWallAtItsSpeedAndNarrowsTheHopper) {
  Session s(scene());
  s.apply(SetWallGap{0.015});
  EXPECT_DOUBLE_EQ(hopper(s).params().region_max.y(), 0.015);
  EXPECT_DOUBLE_EQ(hopper(s).params().rate, 20.0 * 15.0);
  s.apply(Resume{});
  int frames = 0;
  while (s.sim().walls_moving() && frames < 10000) {
    s.advance();
    ++frames;
  }
  EXPECT_DOUBLE_EQ(s.wall_position(), 0.015);
  // 5 mm at 0.05 m/s: 0.1 s, to within one frame.
  const double frame_s = s.steps_per_frame() * s.sim().dt();
  EXPECT_NEAR(s.sim().time(), 0.005 / s.limits().wall_speed, frame_s + 1e-12);
  EXPECT_THROW(s.apply(SetWallGap{0.03}), InputError); // beyond the rough base
  EXPECT_THROW(s.apply(SetWallGap{0.001}), InputError);
}

TEST(Steer, TiltTurnsGravity) {
  Session s(scene());
  s.apply(SetTilt{20});
  const double t = 20 * std::numbers::pi / 180;
  EXPECT_NEAR(s.sim().gravity().x(), 9.81 * std::sin(t), 1e-12);
  EXPECT_NEAR(s.sim().gravity().z(), -9.81 * std::cos(t), 1e-12);
  EXPECT_THROW(s.apply(SetTilt{75}), InputError);
}

TEST(Steer, PauseRunStepAndReset) {
  Session s(scene());
  s.advance(); // paused: nothing
  EXPECT_EQ(s.sim().step_count(), 0);
  s.apply(Step{7});
  s.advance();
  EXPECT_EQ(s.sim().step_count(), 7);
  s.apply(Resume{});
  s.advance();
  EXPECT_EQ(s.sim().step_count(), 7 + s.steps_per_frame());
  s.apply(Pause{});
  s.advance();
  EXPECT_EQ(s.sim().step_count(), 7 + s.steps_per_frame());
  s.apply(SetHopperRate{40});
  s.apply(Reset{});
  EXPECT_EQ(s.sim().step_count(), 0);
  EXPECT_DOUBLE_EQ(s.hopper_rate(), 20.0); // the scene's again
  // The observers record from the start again.
  ASSERT_NE(s.series("heap_area_m2"), nullptr);
  EXPECT_EQ(s.series("heap_area_m2")->t.size(), 1u);
}

TEST(Steer, ColourFieldAndRangeAreChecked) {
  Session s(scene());
  s.apply(SetColorField{"vx"});
  EXPECT_EQ(s.color_field(), "vx");
  EXPECT_THROW(s.apply(SetColorField{"temperature"}), std::invalid_argument);
  s.apply(SetColorRange{std::make_pair(0.0, 0.5)});
  EXPECT_EQ(s.color_range()->second, 0.5);
  EXPECT_THROW(s.apply(SetColorRange{std::make_pair(0.5, 0.5)}), InputError);
  s.apply(SetColorRange{});
  EXPECT_FALSE(s.color_range().has_value());
}

TEST(Steer, AnalyseGrowthSaysWhyThereIsNoFitYet) {
  Session s(scene());
  s.apply(AnalyseGrowth{});
  EXPECT_FALSE(s.growth().fit.has_value());
  EXPECT_FALSE(s.growth().error.empty());
  EXPECT_EQ(s.growth().samples, 1u);
}

// With [observe.fields] the front end plots and fits the coarse-grained A_t,
// as `heapflow analyze` does; without, the grain count.
TEST(Steer, AnalyseFitsTheFieldsAreaWhenTheSceneHasFields) {
  EXPECT_STREQ(Session(scene()).heap_area_name(), "heap_area_m2");
  Session s(scene(), {"observe.fields.every_s=0.005"});
  EXPECT_STREQ(s.heap_area_name(), "heap_area_cg_m2");
  s.apply(Step{2000});
  s.advance();
  const Series* cg = s.series("heap_area_cg_m2");
  ASSERT_NE(cg, nullptr);
  ASSERT_NE(cg->t.size(), s.series("heap_area_m2")->t.size()); // its own schedule
  s.apply(AnalyseGrowth{});
  EXPECT_EQ(s.growth().samples, cg->t.size());
}

TEST(SteerScript, ParsesEveryCommand) {
  const auto lines = parse_script("# a comment\n"
                                  "rate 30\n"
                                  "gap 0.015   # narrower\n"
                                  "tilt 25\nrun\npause\nreset\nstep 10\nfield vx\n"
                                  "range 0 0.5\nrange auto\nanalyse\nframes 3\nwait_wall\n"
                                  "screenshot a.png\nexpect_image b.png 1.5\nprint\nquit\n",
                                  "s.txt");
  ASSERT_EQ(lines.size(), 17u);
  EXPECT_EQ(lines[0].line, 2);
  EXPECT_DOUBLE_EQ(std::get<SetHopperRate>(std::get<Command>(lines[0].action)).per_s_per_mm, 30);
  EXPECT_DOUBLE_EQ(std::get<SetWallGap>(std::get<Command>(lines[1].action)).width_m, 0.015);
  EXPECT_EQ(std::get<Step>(std::get<Command>(lines[6].action)).steps, 10);
  EXPECT_FALSE(std::get<SetColorRange>(std::get<Command>(lines[9].action)).range.has_value());
  EXPECT_EQ(std::get<Frames>(std::get<WindowAction>(lines[11].action)).count, 3);
  const auto& e = std::get<ExpectImage>(std::get<WindowAction>(lines[14].action));
  EXPECT_EQ(e.baseline, "b.png");
  EXPECT_DOUBLE_EQ(e.tolerance, 1.5);
}

TEST(SteerScript, ErrorsNameFileLineAndForm) {
  auto message = [](const std::string& text) {
    try {
      parse_script(text, "s.txt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("run\nrate fast\n"), "s.txt:2: 'rate': 'fast' is not a number");
  EXPECT_EQ(message("step 0\n"), "s.txt:1: 'step': '0' is not a whole number of at least 1");
  EXPECT_EQ(message("gap\n"), "s.txt:1: 'gap' takes W [m]");
  EXPECT_NE(message("jump 3\n").find("s.txt:1: unknown command 'jump'"), std::string::npos);
}

} // namespace
} // namespace hf::steer
