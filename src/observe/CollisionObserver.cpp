#include "observe/CollisionObserver.hpp"

#include <cmath>
#include <limits>

namespace hf {

void ContactTimer::sample(double t, double gap, double vn) {
  if (m_has_prev) {
    switch (m_phase) {
    case Phase::approach:
      if (gap <= 0) {
        m_t_start = m_prev_t + (t - m_prev_t) * m_prev_gap / (m_prev_gap - gap);
        m_v_before = m_prev_vn; // no force acts before the contact
        m_phase = Phase::contact;
      }
      break;
    case Phase::contact:
      if (gap > 0) {
        m_t_end = m_prev_t + (t - m_prev_t) * (-m_prev_gap) / (gap - m_prev_gap);
        m_phase = Phase::separated;
      }
      break;
    case Phase::separated:
      // The sample after the first separated one: the last half-kick with a
      // contact force is behind us, so this velocity is the rebound velocity.
      m_v_after = vn;
      m_phase = Phase::done;
      break;
    case Phase::done:
      break;
    }
  }
  m_prev_t = t;
  m_prev_gap = gap;
  m_prev_vn = vn;
  m_has_prev = true;
}

double ContactTimer::restitution() const {
  return std::fabs(m_v_after) / std::fabs(m_v_before);
}

namespace {
void report(const ContactTimer& timer, Results& out) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.emplace_back("restitution", timer.complete() ? timer.restitution() : nan);
  out.emplace_back("contact_duration_s", timer.complete() ? timer.duration() : nan);
}
} // namespace

void PairCollisionObserver::observe(const Simulation& sim) {
  const ParticleStore& s = sim.particles();
  const auto i = s.index_of(m_a), j = s.index_of(m_b);
  if (i < 0 || j < 0) return;
  const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
  const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double vn =
      ((s.vx[i] - s.vx[j]) * dx + (s.vy[i] - s.vy[j]) * dy + (s.vz[i] - s.vz[j]) * dz) / r;
  m_timer.sample(sim.time(), r - s.radius[i] - s.radius[j], vn);
}

void PairCollisionObserver::results(const Simulation&, Results& out) const {
  report(m_timer, out);
}

void WallCollisionObserver::observe(const Simulation& sim) {
  const ParticleStore& s = sim.particles();
  const auto i = s.index_of(m_id);
  if (i < 0) return;
  const Plane& w = sim.walls()[m_wall];
  const Vec3 p(s.x[i], s.y[i], s.z[i]);
  const Vec3 v(s.vx[i], s.vy[i], s.vz[i]);
  m_timer.sample(sim.time(), (p - w.point).dot(w.normal) - s.radius[i], v.dot(w.normal));
}

void WallCollisionObserver::results(const Simulation&, Results& out) const {
  report(m_timer, out);
}

} // namespace hf
