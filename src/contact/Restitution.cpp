#include "contact/Restitution.hpp"

#include <cmath>
#include <numbers>

namespace hf {
namespace {
constexpr double pi = std::numbers::pi;

// Dimensionless motion with omega_0 = 1 and v0 = 1: delta(t) = e^{-zeta t}
// sin(w t)/w, w = sqrt(1 - zeta^2).
struct Clipped {
  double t_star, velocity, overlap, w;
};
Clipped clipped(double zeta) {
  const double w = std::sqrt(1.0 - zeta * zeta);
  const double phase = pi - std::atan2(2.0 * zeta * w, 1.0 - 2.0 * zeta * zeta);
  const double t_star = phase / w;
  const double decay = std::exp(-zeta * t_star);
  const double velocity = decay * (std::cos(phase) - zeta / w * std::sin(phase)); // d(delta)/dt
  const double overlap = decay * std::sin(phase) / w;
  return {t_star, velocity, overlap, w};
}
} // namespace

double damping_ratio_from_restitution(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(pi * pi + l * l);
}

double restitution_from_damping_ratio(double zeta) {
  return std::exp(-pi * zeta / std::sqrt(1.0 - zeta * zeta));
}

double clipped_restitution_from_damping_ratio(double zeta) {
  if (zeta <= 0) return 1.0;
  return -clipped(zeta).velocity;
}

double clipped_restitution_min() {
  return clipped_restitution_from_damping_ratio(0.999);
}

double clipped_damping_ratio_from_restitution(double e) {
  if (e >= 1.0) return 0.0;
  // e(zeta) decreases monotonically on (0, 1): bisect to machine precision.
  double lo = 0.0, hi = 0.999;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (clipped_restitution_from_damping_ratio(mid) > e)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double collision_time(double k_n, double m_eff, double c_n) {
  const double eta = c_n / (2.0 * m_eff);
  return pi / std::sqrt(k_n / m_eff - eta * eta);
}

ClippedTimes clipped_times(double zeta) {
  const Clipped c = clipped(zeta);
  const double t_c = pi / c.w;
  return {c.t_star / t_c, (c.t_star + c.overlap / -c.velocity) / t_c};
}

} // namespace hf
