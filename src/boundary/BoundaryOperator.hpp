#pragma once
// Boundaries add or remove particles (walls are geometry, boundaries are
// operators, as in MercuryDPM's Walls and Boundaries). The simulation applies every operator at a
// fixed interval of steps, serially, so the result does not depend on the thread count.
#include "core/ParticleStore.hpp"

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace hf {

struct BoundaryChange {
  std::vector<std::uint8_t> remove; // per current particle: 1 to remove
  std::vector<ParticleInit> add;    // new particles; they overlap nothing
};

using Counters = std::vector<std::pair<std::string, double>>;

// The value of a named counter, 0 when no operator reports it.
inline double counter(const Counters& c, const std::string& name) {
  for (const auto& [k, v] : c)
    if (k == name) return v;
  return 0;
}

class BoundaryOperator {
public:
  virtual ~BoundaryOperator() = default;
  virtual std::string name() const = 0;
  // Marks particles to remove and appends particles to add. `elapsed` [s] is
  // the simulated time since the previous call.
  virtual void apply(const ParticleStore& s, double time, double elapsed, BoundaryChange& c) = 0;
  // Named totals for summary.json and the series (inserted, m_out_kg, ...).
  virtual void counters(Counters& out) const = 0;
  // Everything apply() depends on, for checkpoints (generator state, counters).
  virtual void write_state(std::ostream& out) const = 0;
  virtual void read_state(std::istream& in) = 0;
};

} // namespace hf
