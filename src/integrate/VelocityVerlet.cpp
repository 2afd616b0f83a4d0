#include "integrate/VelocityVerlet.hpp"

#include <algorithm>

namespace hf {

namespace {
// Half a kick: v += dt/2 F/m, and w += dt/2 T/I with rotation [m/s, rad/s].
inline void half_kick(ParticleStore& s, std::size_t i, double half, bool rotation) {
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
} // namespace

double verlet_first_half(ParticleStore& s, double dt, bool rotation, const std::vector<double>& rx,
                         const std::vector<double>& ry, const std::vector<double>& rz,
                         const RowSplit& split) {
  const std::size_t n = s.size();
  const double half = 0.5 * dt;
  double worst = 0;
  const int threads = RowSplit::threads(n);
#pragma omp parallel num_threads(threads) reduction(max : worst) if (threads > 1)
  {
    const auto [begin, end] =
        split.rows(n, std::size_t(omp_get_thread_num()), std::size_t(omp_get_num_threads()));
    for (std::size_t i = begin; i < end; ++i) {
      half_kick(s, i, half, rotation);
      s.x[i] += dt * s.vx[i];
      s.y[i] += dt * s.vy[i];
      s.z[i] += dt * s.vz[i];
      const double dx = s.x[i] - rx[i], dy = s.y[i] - ry[i], dz = s.z[i] - rz[i];
      worst = std::max(worst, dx * dx + dy * dy + dz * dz);
    }
  }
  return worst;
}

void verlet_second_half(ParticleStore& s, double dt, bool rotation, const RowSplit& split) {
  const std::size_t n = s.size();
  const double half = 0.5 * dt;
  const int threads = RowSplit::threads(n);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const auto [begin, end] =
        split.rows(n, std::size_t(omp_get_thread_num()), std::size_t(omp_get_num_threads()));
    for (std::size_t i = begin; i < end; ++i)
      half_kick(s, i, half, rotation);
  }
}

} // namespace hf
