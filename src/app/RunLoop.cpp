#include "app/RunLoop.hpp"

#include <algorithm>

namespace hf {

RunLoop::RunLoop(Simulation& sim, std::int64_t last_step) : m_sim(sim), m_last(last_step) {}

// The first multiple of `every` after the current step, at most the last
// step; past the end once the last step is reached.
std::int64_t RunLoop::next_due(std::int64_t every) const {
  const std::int64_t now = m_sim.step_count();
  if (now >= m_last) return m_last + 1;
  return std::min(m_last, (now / every + 1) * every);
}

void RunLoop::every(std::int64_t every_steps, std::function<void()> fire) {
  every_steps = std::max<std::int64_t>(1, every_steps);
  m_triggers.push_back({every_steps, next_due(every_steps), std::move(fire)});
}

void RunLoop::observe(const std::vector<std::unique_ptr<Observer>>& observers) {
  for (const auto& ob : observers) {
    Observer* o = ob.get();
    every(o->interval(), [this, o] { o->observe(m_sim); });
  }
}

void RunLoop::at_each_stop(std::function<void()> fire) {
  m_triggers.push_back({0, 0, std::move(fire)});
}

void RunLoop::before_each_stretch(std::function<void(std::int64_t)> fire) {
  m_before = std::move(fire);
}

bool RunLoop::finished() const {
  return m_sim.step_count() >= m_last;
}

void RunLoop::run_to(std::int64_t step) {
  const std::int64_t end = std::min(step, m_last);
  while (m_sim.step_count() < end) {
    std::int64_t until = end;
    for (const Trigger& t : m_triggers)
      if (t.every > 0) until = std::min(until, std::max(t.due, m_sim.step_count() + 1));
    if (m_before) m_before(until - m_sim.step_count());
    m_sim.step(until - m_sim.step_count());
    for (Trigger& t : m_triggers) {
      if (t.every == 0) {
        t.fire();
      } else if (m_sim.step_count() >= t.due) {
        t.fire();
        t.due = next_due(t.every);
      }
    }
  }
}

} // namespace hf
