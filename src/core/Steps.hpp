#pragma once
// A simulated time as a whole number of time steps.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace hf {

// The most steps a run may take (scene/Build.cpp, docs/scene-format.md
// "Limits"): 1e12 steps is years on 2 cores.
inline constexpr std::int64_t kMaxSteps = 1'000'000'000'000;

// `seconds` / dt rounded to whole steps, at least 1 and at most kMaxSteps.
// An interval longer than any run is then "once", and the conversion is
// always defined: llround(1e300) is not (x86 gives INT64_MIN, which
// max(1, .) made an observer fire at every step).
inline std::int64_t steps_in(double seconds, double dt) {
  const double n = seconds / dt;
  if (!(n < double(kMaxSteps))) return kMaxSteps; // and NaN
  return std::max<std::int64_t>(1, std::llround(n));
}

} // namespace hf
