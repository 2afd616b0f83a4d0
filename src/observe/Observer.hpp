#pragma once
// Observers read a const view of the simulation on a trigger and report named
// results; they never change the state (as HOOMD-blue's Analyzer).
#include "sim/Simulation.hpp"

#include <cstdint>
#include <istream>
#include <ostream>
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
  // Checkpoints: an observer that can carry its state across a resume says
  // so and writes what its later results depend on.
  virtual bool resumable() const { return false; }
  virtual std::string name() const = 0;
  virtual void write_state(std::ostream&) const {}
  virtual void read_state(std::istream&) {}
};

} // namespace hf
