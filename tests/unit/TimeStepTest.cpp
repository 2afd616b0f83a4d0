#include "integrate/TimeStep.hpp"
#include "core/Error.hpp"

#include <gtest/gtest.h>

namespace hf {

TEST(TimeStep, DerivedFromCollisionTime) {
  TimeStepPolicy p;
  p.steps_per_collision = 50;
  EXPECT_DOUBLE_EQ(choose_time_step(1e-4, p, "s.toml"), 2e-6);
}

TEST(TimeStep, CoarseStepIsRefusedNamingTc) {
  TimeStepPolicy p;
  p.steps_per_collision = 8;
  try {
    choose_time_step(2.5e-5, p, "s.toml");
    FAIL() << "dt = t_c/8 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t_c = 2.5e-05 s"), std::string::npos) << e.what();
  }
  p.allow_coarse_dt = true;
  EXPECT_DOUBLE_EQ(choose_time_step(2.5e-5, p, "s.toml"), 2.5e-5 / 8);
}

TEST(TimeStep, ExplicitStepIsChecked) {
  TimeStepPolicy p;
  p.dt = 1e-5;
  EXPECT_THROW(choose_time_step(5e-5, p, "s.toml"), InputError);
  p.dt = 1e-6;
  EXPECT_DOUBLE_EQ(choose_time_step(5e-5, p, "s.toml"), 1e-6);
}

} // namespace hf
