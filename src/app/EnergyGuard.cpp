#include "app/EnergyGuard.hpp"

#include <fmt/core.h>

#include <cmath>

namespace hf {

EnergyBalance energy_balance(const Simulation& sim) {
  const ContactPass& law = sim.contact();
  const ParticleStore& s = sim.particles();
  const Vec3& g = sim.gravity();
  EnergyBalance e;
  e.kinetic = kinetic_energy(s);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.state[i] != ParticleState::free) continue;
    // U = -m g . x
    e.gravitational -= s.mass[i] * (g.x() * s.x[i] + g.y() * s.y[i] + g.z() * s.z[i]);
    for (const Plane& w : sim.walls()) {
      const double gap = (s.x[i] - w.point.x()) * w.normal.x() +
                         (s.y[i] - w.point.y()) * w.normal.y() +
                         (s.z[i] - w.point.z()) * w.normal.z() - s.radius[i];
      if (gap < 0) e.elastic += law.elastic_energy(-gap, s.radius[i], s.material[i], s.material[i]);
    }
  }
  const PairList& pl = sim.pairs();
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k) {
      const std::uint32_t j = pl.partner[k];
      double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const double dz = s.z[i] - s.z[j];
      const PeriodicBox& box = sim.box(); // nearest image across periodic sides
      if (box.periodic_x) dx -= box.length_x() * std::round(dx / box.length_x());
      if (box.periodic_y) dy -= box.length_y() * std::round(dy / box.length_y());
      const double overlap = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (overlap > 0)
        e.elastic +=
            law.elastic_energy(overlap, s.radius[i] * s.radius[j] / (s.radius[i] + s.radius[j]),
                               s.material[i], s.material[j]);
    }
  return e;
}

std::optional<std::string> EnergyGuard::check(const Simulation& sim) {
  const EnergyBalance e = energy_balance(sim);
  const double total = e.total();
  m_kinetic_max = std::max(m_kinetic_max, e.kinetic);
  if (!m_started || total < m_lowest) {
    m_lowest = total;
    m_lowest_step = sim.step_count();
    m_started = true;
    return std::nullopt;
  }
  const double rise = total - m_lowest;
  const double scale = m_kinetic_max;
  if (scale > 0 && rise > m_tolerance * scale)
    return fmt::format(
        "energy guard: the total energy rose by {:.3g} J ({:.3g} % of the largest "
        "kinetic energy, {:.3g} J) between step {} and step {}, in a scene that only "
        "dissipates: dt = {:.4g} s does not resolve the contacts; use at least 10 "
        "steps per collision (time.steps_per_collision)",
        rise, 100 * rise / scale, scale, m_lowest_step, sim.step_count(), sim.dt());
  return std::nullopt;
}

} // namespace hf
