#pragma once
// Observers read a const view of the simulation on a trigger and report named
// results; they never change the state (design.md, HOOMD's Analyzer).
#include "sim/Simulation.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hf {

using Results = std::vector<std::pair<std::string, double>>;

class Observer {
public:
  virtual ~Observer() = default;
  // Called before the first step and then every interval() steps.
  virtual std::int64_t interval() const { return 1; }
  virtual void observe(const Simulation& sim) = 0;
  // Called once with the final state.
  virtual void results(const Simulation& sim, Results& out) const = 0;
};

} // namespace hf
