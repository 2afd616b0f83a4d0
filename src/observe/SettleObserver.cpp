#include "observe/SettleObserver.hpp"

#include <algorithm>
#include <cmath>

namespace hf {

void SettleObserver::results(const Simulation& sim, Results& out) const {
  const ParticleStore& s = sim.particles();
  double max_speed = 0, kinetic = 0, fastest_z = 0, fastest_x = 0, fastest_y = 0,
         top = -std::numeric_limits<double>::infinity();
  std::size_t outside = 0, nonfinite = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double v2 = s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i];
    const double w2 = s.wx[i] * s.wx[i] + s.wy[i] * s.wy[i] + s.wz[i] * s.wz[i];
    if (!std::isfinite(v2) || !std::isfinite(w2) || !std::isfinite(s.x[i] + s.y[i] + s.z[i])) {
      ++nonfinite;
      continue;
    }
    if (std::sqrt(v2) > max_speed) {
      max_speed = std::sqrt(v2);
      fastest_x = s.x[i];
      fastest_y = s.y[i];
      fastest_z = s.z[i];
    }
    // E_k = 1/2 m v^2 + 1/2 I w^2 [J]; 1/I is 0 for frozen grains (w = 0 there).
    kinetic += 0.5 * s.mass[i] * v2 + (s.inv_inertia[i] > 0 ? 0.5 * w2 / s.inv_inertia[i] : 0.0);
    const double c[3] = {s.x[i], s.y[i], s.z[i]};
    for (int d = 0; d < 3; ++d)
      if (c[d] < m_min[d] || c[d] > m_max[d]) {
        ++outside;
        break;
      }
    top = std::max(top, s.z[i] + s.radius[i]);
  }
  out.emplace_back("max_speed_m_per_s", max_speed);
  out.emplace_back("fastest_grain_x_m", fastest_x);
  out.emplace_back("fastest_grain_y_m", fastest_y);
  out.emplace_back("fastest_grain_z_m", fastest_z);
  out.emplace_back("kinetic_energy_j", kinetic);
  out.emplace_back("outside_box", static_cast<double>(outside));
  out.emplace_back("nonfinite", static_cast<double>(nonfinite));
  out.emplace_back("packing_top_m", top);
}

} // namespace hf
