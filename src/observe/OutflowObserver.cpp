#include "observe/OutflowObserver.hpp"

#include "core/BinaryIO.hpp"

namespace hf {
void OutflowObserver::observe(const Simulation& sim) {
  const Counters c = sim.boundary_counters();
  const double t = sim.time(), m = counter(c, "m_out_kg");
  m_store.append("m_out_kg", t, m);
  m_store.append("inserted", t, counter(c, "inserted"));
  m_store.append("present", t, static_cast<double>(sim.particles().count_free()));
  // Q_out over a full interval only: the run's final sample may come a few
  // steps after the previous one.
  const double full = 0.5 * static_cast<double>(m_interval) * sim.dt();
  if (m_last_t >= 0 && t - m_last_t < full) return;
  if (m_last_t >= 0) {
    m_last_q = (m - m_last_m) / (t - m_last_t); // [kg/s]
    m_store.append("q_out_kg_per_s", t, m_last_q);
  }
  m_last_t = t;
  m_last_m = m;
}

void OutflowObserver::results(const Simulation&, Results& out) const {
  out.emplace_back("q_out_final", m_last_q);
}

void OutflowObserver::write_state(std::ostream& out) const {
  write_pod(out, m_last_t);
  write_pod(out, m_last_m);
  write_pod(out, m_last_q);
}
void OutflowObserver::read_state(std::istream& in) {
  read_pod(in, m_last_t);
  read_pod(in, m_last_m);
  read_pod(in, m_last_q);
}

} // namespace hf
