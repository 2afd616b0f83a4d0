#pragma once
// Ordinary least squares y = intercept + slope x, with standard errors and R^2
// (textbook formulas, e.g. Press et al., Numerical Recipes 3rd ed., sec. 15.2).
#include <cstddef>
#include <vector>

namespace hf {

struct LinearFit {
  double intercept = 0, slope = 0;               // units of y, y/x
  double intercept_stderr = 0, slope_stderr = 0; // same units
  double r2 = 0;                                 // coefficient of determination [-]
  std::size_t n = 0;                             // points used
};

// Throws std::invalid_argument for fewer than 2 points or all x equal.
LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

} // namespace hf
