#pragma once
// Steady-state averages of a recorded series.
#include <cstddef>
#include <vector>

namespace hf {

struct WindowMean {
  double mean = 0, stddev = 0; // units of the series
  double t_from = 0;           // [s] first sample averaged
  std::size_t n = 0;
};

// Mean and standard deviation of the finite samples at t >= t_from; throws
// std::invalid_argument when there are none.
WindowMean window_mean(const std::vector<double>& t, const std::vector<double>& v, double t_from);

} // namespace hf
