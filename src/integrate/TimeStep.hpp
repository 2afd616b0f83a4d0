#pragma once

namespace hf {

struct TimeStepPolicy {
  double steps_per_collision = 50; // dt = t_c / steps_per_collision
  double dt = 0;                   // explicit step [s]; 0: derive from t_c
  bool allow_coarse_dt = false;    // allow dt > t_c / 10
};

// The time step for a collision time t_c [s] of the stiffest pair. Throws
// InputError naming t_c when dt > t_c/10 and coarse steps are not allowed:
// then a contact spans fewer than ten steps and overlaps, e and energy go wrong.
double choose_time_step(double t_c, const TimeStepPolicy& policy, const char* where);

} // namespace hf
