#include "integrate/TimeStep.hpp"

#include "core/Error.hpp"

#include <fmt/core.h>

namespace hf {

double choose_time_step(double t_c, const TimeStepPolicy& policy, const char* where) {
  const double dt = policy.dt > 0 ? policy.dt : t_c / policy.steps_per_collision;
  if (dt > t_c / 10.0 && !policy.allow_coarse_dt)
    throw InputError(fmt::format(
        "{}: time: dt = {:.4g} s exceeds t_c/10 = {:.4g} s (collision time of the stiffest pair "
        "t_c = {:.4g} s); use a smaller dt or steps_per_collision >= 10, or set "
        "allow_coarse_dt = true",
        where, dt, t_c / 10.0, t_c));
  return dt;
}

} // namespace hf
