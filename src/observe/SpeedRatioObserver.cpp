#include "observe/SpeedRatioObserver.hpp"

#include <cmath>

namespace hf {

namespace {
double speed(const ParticleStore& s, std::int64_t i) {
  return std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
}
} // namespace

void SpeedRatioObserver::observe(const Simulation& sim) {
  const auto i = sim.particles().index_of(m_id);
  if (i >= 0 && m_initial_speed < 0) m_initial_speed = speed(sim.particles(), i);
}

void SpeedRatioObserver::results(const Simulation& sim, Results& out) const {
  const ParticleStore& s = sim.particles();
  const auto i = s.index_of(m_id);
  if (i < 0 || m_initial_speed <= 0) return;
  out.emplace_back("final_speed_ratio", speed(s, i) / m_initial_speed);
  // Contact point below the centre: v + w x (0, 0, -R).
  const double r = s.radius[i];
  const double sx = s.vx[i] - s.wy[i] * r, sy = s.vy[i] + s.wx[i] * r;
  out.emplace_back("final_slip_ratio", std::sqrt(sx * sx + sy * sy) / m_initial_speed);
}

} // namespace hf
