#pragma once
#include "boundary/BoundaryOperator.hpp"
#include "core/Random.hpp"

namespace hf {

// Inserts grains at a set rate inside a box at the upstream end of the channel,
// at random positions from a seeded generator, never overlapping a grain
// already there. What it cannot place (the box is full) stays owed and is
// tried again at the next call: the rate is never lowered silently, and the
// backlog is reported (warning in the log, insertion_shortfall in summary.json).
class Hopper final : public BoundaryOperator {
public:
  struct Params {
    Vec3 region_min, region_max; // box the grains are placed in, whole [m]
    double rate = 0;             // [particles/s], over the whole width
    double radius = 0;           // mean radius [m]
    double polydispersity = 0;   // radii uniform in R (1 +- p) [-]
    double density = 0;          // [kg/m^3]
    std::uint16_t material = 0;
    Vec3 velocity{0, 0, 0}; // of an inserted grain [m/s]
    int attempts = 40;      // random positions tried per grain
    // When >= 0, the box follows the pile under it: at each call its bottom
    // is put this far above the pile's surface (pile_surface), never below
    // region_min.z nor more than max_rise above it [m].
    double surface_gap = -1;
    double max_rise = 0; // [m]
    std::uint64_t seed = 1;
  };
  explicit Hopper(const Params& p);
  std::string name() const override { return "hopper"; }
  void apply(const ParticleStore& s, double time, double elapsed, BoundaryChange& c) override;
  void counters(Counters& out) const override;
  void write_state(std::ostream& out) const override;
  void read_state(std::istream& in) override;
  const Params& params() const { return m_p; }
  // Steering (src/steer): a new rate [particles/s] and insertion box [m],
  // from the next call on. Grains owed under the old rate stay owed.
  void set_rate(double rate) { m_p.rate = rate; }
  void set_region(const Vec3& lo, const Vec3& hi) {
    m_p.region_min = lo;
    m_p.region_max = hi;
  }

private:
  Params m_p;
  Random m_rng;
  double m_owed = 0; // grains due but not yet placed [-]
  double m_rise = 0; // [m], from the last call's surface
  double follow_surface(const ParticleStore& s) const;
  std::int64_t m_inserted = 0;
  double m_mass_in = 0; // [kg]
  bool m_warned = false;
};

} // namespace hf
