#include "integrate/VelocityVerlet.hpp"

#include <algorithm>

namespace hf {

double verlet_first_half(ParticleStore& s, double dt, bool rotation, const std::vector<double>& rx,
                         const std::vector<double>& ry, const std::vector<double>& rz) {
  const std::size_t n = s.size();
  const double half = 0.5 * dt;
  double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const double k = half * s.inv_mass[i];
    s.vx[i] += k * s.fx[i];
    s.vy[i] += k * s.fy[i];
    s.vz[i] += k * s.fz[i];
    s.x[i] += dt * s.vx[i];
    s.y[i] += dt * s.vy[i];
    s.z[i] += dt * s.vz[i];
    const double dx = s.x[i] - rx[i], dy = s.y[i] - ry[i], dz = s.z[i] - rz[i];
    worst = std::max(worst, dx * dx + dy * dy + dz * dz);
  }
  if (rotation) {
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      const double k = half * s.inv_inertia[i];
      s.wx[i] += k * s.tx[i];
      s.wy[i] += k * s.ty[i];
      s.wz[i] += k * s.tz[i];
    }
  }
  return worst;
}

void verlet_second_half(ParticleStore& s, double dt, bool rotation) {
  const std::size_t n = s.size();
  const double half = 0.5 * dt;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const double k = half * s.inv_mass[i];
    s.vx[i] += k * s.fx[i];
    s.vy[i] += k * s.fy[i];
    s.vz[i] += k * s.fz[i];
    if (rotation) {
      const double q = half * s.inv_inertia[i];
      s.wx[i] += q * s.tx[i];
      s.wy[i] += q * s.ty[i];
      s.wz[i] += q * s.tz[i];
    }
  }
}

} // namespace hf
