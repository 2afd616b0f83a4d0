#include "analysis/Steady.hpp"

#include <cmath>
#include <stdexcept>

namespace hf {

WindowMean window_mean(const std::vector<double>& t, const std::vector<double>& v, double t_from) {
  WindowMean w;
  w.t_from = t_from;
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < std::min(t.size(), v.size()); ++i) {
    if (t[i] < t_from || !std::isfinite(v[i])) continue;
    sum += v[i];
    sum2 += v[i] * v[i];
    ++w.n;
  }
  if (w.n == 0) throw std::invalid_argument("steady window: no samples");
  w.mean = sum / double(w.n);
  w.stddev = std::sqrt(std::max(0.0, sum2 / double(w.n) - w.mean * w.mean));
  return w;
}

} // namespace hf
