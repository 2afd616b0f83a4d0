#pragma once
// m_out(t), the mass that has left through the outlet [kg], and
// Q_out = d m_out / dt over each interval [kg/s], from the outlet's counter;
// also the hopper's inserted count and the grains present.
#include "observe/Observer.hpp"
#include "observe/SeriesStore.hpp"

namespace hf {

class OutflowObserver final : public Observer {
public:
  OutflowObserver(std::int64_t interval_steps, SeriesStore& store)
      : m_interval(interval_steps), m_store(store) {}
  std::int64_t interval() const override { return m_interval; }
  void observe(const Simulation& sim) override;
  void results(const Simulation& sim, Results& out) const override;
  std::string name() const override { return "outflow"; }
  bool resumable() const override { return true; }
  void write_state(std::ostream& out) const override;
  void read_state(std::istream& in) override;

private:
  std::int64_t m_interval;
  SeriesStore& m_store;
  double m_last_t = -1, m_last_m = 0, m_last_q = 0;
};

} // namespace hf
