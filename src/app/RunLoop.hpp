#pragma once
// The one run loop: every command that steps a simulation (`heapflow run`
// and so `sweep`, `study`, `reproduce` and `demo`, which run scenes through
// it, and the front end's steer::Session) steps through a RunLoop, so the
// observers see the same steps whichever drives them.
//
// A trigger fires at the multiples of its period in steps (counted from step
// 0, not from when it was added or last fired) and at the loop's last step;
// a stop trigger fires at every stop, for checks and for what is due by wall
// time (keeping a good state every few seconds) or on demand (the front
// end's commands, applied between stops). The loop steps straight to the
// next due step, so how a stretch is cut (one step at a time, a frame's
// worth, or all at once) changes nothing that a trigger sees.
// (After HOOMD-blue's periodic triggers; see docs/references.md.)
#include "observe/Observer.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

namespace hf {

class RunLoop {
public:
  // A loop with no last step (the front end).
  static constexpr std::int64_t open_ended = std::numeric_limits<std::int64_t>::max() / 4;

  RunLoop(Simulation& sim, std::int64_t last_step);

  // fire() at the multiples of `every` steps after the current one, and at the last step.
  void every(std::int64_t every_steps, std::function<void()> fire);
  // Each observer at the multiples of its interval(), in the order given.
  void observe(const std::vector<std::unique_ptr<Observer>>& observers);
  // fire() at every stop, in its place among the triggers.
  void at_each_stop(std::function<void()> fire);
  // fire(steps) before each stretch of steps (e.g. to choose the threads).
  void before_each_stretch(std::function<void(std::int64_t)> fire);

  // Steps to min(step, last step), stopping where a trigger is due and
  // firing the triggers there in the order they were added.
  void run_to(std::int64_t step);
  std::int64_t last_step() const { return m_last; }
  bool finished() const;

private:
  struct Trigger {
    std::int64_t every = 0; // 0: at every stop
    std::int64_t due = 0;
    std::function<void()> fire;
  };
  std::int64_t next_due(std::int64_t every) const;

  Simulation& m_sim;
  std::int64_t m_last;
  std::vector<Trigger> m_triggers;
  std::function<void(std::int64_t)> m_before;
};

} // namespace hf
