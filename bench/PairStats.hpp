#pragma once
// Counts of the half pair list for the benchmarks' reports: how many pairs the
// list holds and how many of them overlap now (the contacts the law sees).
#include "sim/Simulation.hpp"

#include <cstddef>
#include <cstdint>

namespace hf::bench {

// Pairs of the list whose spheres overlap now.
inline std::size_t touching_pairs(const Simulation& sim) {
  const ParticleStore& s = sim.particles();
  const PairList& pl = sim.pairs();
  const bool periodic = !pl.shift_x.empty();
  const double lx = sim.box().length_x(), ly = sim.box().length_y();
  std::size_t count = 0;
  for (std::size_t i = 0; i + 1 < pl.row_start.size(); ++i)
    for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k) {
      const std::uint32_t j = pl.partner[k];
      double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      if (periodic) {
        dx += pl.shift_x[k] * lx;
        dy += pl.shift_y[k] * ly;
      }
      const double dz = s.z[i] - s.z[j];
      const double sum_r = s.radius[i] + s.radius[j];
      count += dx * dx + dy * dy + dz * dz < sum_r * sum_r;
    }
  return count;
}

} // namespace hf::bench
