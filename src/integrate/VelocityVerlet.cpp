#include "integrate/VelocityVerlet.hpp"

#include <algorithm>

namespace hf {

namespace {
// The arrays a half kick reads and writes, as unaliased pointers so that the
// loops vectorise (through the vectors themselves the compiler must assume
// that a store to one may change another's data pointer).
struct KickArrays {
  double* __restrict vx, * __restrict vy, * __restrict vz;
  double* __restrict wx, * __restrict wy, * __restrict wz;
  const double* __restrict fx, * __restrict fy, * __restrict fz;
  const double* __restrict tx, * __restrict ty, * __restrict tz;
  const double* __restrict inv_mass, * __restrict inv_inertia;
  explicit KickArrays(ParticleStore& s)
      : vx(s.vx.data()), vy(s.vy.data()), vz(s.vz.data()), wx(s.wx.data()), wy(s.wy.data()),
        wz(s.wz.data()), fx(s.fx.data()), fy(s.fy.data()), fz(s.fz.data()), tx(s.tx.data()),
        ty(s.ty.data()), tz(s.tz.data()), inv_mass(s.inv_mass.data()),
        inv_inertia(s.inv_inertia.data()) {}
};

// Half a kick: v += dt/2 F/m, and w += dt/2 T/I with rotation [m/s, rad/s].
template <bool Rotation> inline void half_kick(const KickArrays& a, std::size_t i, double half) {
  const double k = half * a.inv_mass[i];
  a.vx[i] += k * a.fx[i];
  a.vy[i] += k * a.fy[i];
  a.vz[i] += k * a.fz[i];
  if constexpr (Rotation) {
    const double q = half * a.inv_inertia[i];
    a.wx[i] += q * a.tx[i];
    a.wy[i] += q * a.ty[i];
    a.wz[i] += q * a.tz[i];
  }
}

// Grain q's first half (a kick, then the drift); returns its squared
// displacement from the reference position [m^2].
template <bool Rotation>
inline double kick_drift(const KickArrays& a, double* __restrict x, double* __restrict y,
                         double* __restrict z, const double* __restrict rx,
                         const double* __restrict ry, const double* __restrict rz, std::size_t q,
                         double dt) {
  half_kick<Rotation>(a, q, 0.5 * dt);
  x[q] += dt * a.vx[q];
  y[q] += dt * a.vy[q];
  z[q] += dt * a.vz[q];
  const double dx = x[q] - rx[q], dy = y[q] - ry[q], dz = z[q] - rz[q];
  return dx * dx + dy * dy + dz * dz;
}

// One thread's rows [begin, end) of the first half, after the last step's
// second half if Second; returns the largest squared displacement. The
// maximum is kept per lane of 8 and taken over the lanes at the end: a
// maximum does not depend on the order it is taken in, and the lanes let the
// loop vectorise. With Second, each grain gets the same two half kicks in the
// same order as from two passes (dt/2 each, never one kick of dt), so the
// result is the same bit for bit, with one pass over the arrays instead of two.
template <bool Rotation, bool Second>
double first_half_rows(ParticleStore& s, double dt, const std::vector<double>& ref_x,
                       const std::vector<double>& ref_y, const std::vector<double>& ref_z,
                       std::size_t begin, std::size_t end) {
  const KickArrays a(s);
  double* __restrict x = s.x.data(), * __restrict y = s.y.data(), * __restrict z = s.z.data();
  const double* __restrict rx = ref_x.data(), * __restrict ry = ref_y.data(),
                           * __restrict rz = ref_z.data();
  constexpr std::size_t L = 8;
  double lane[L] = {};
  std::size_t i = begin;
  for (; i + L <= end; i += L)
#pragma GCC ivdep
    for (std::size_t l = 0; l < L; ++l) {
      if constexpr (Second) half_kick<Rotation>(a, i + l, 0.5 * dt);
      const double d2 = kick_drift<Rotation>(a, x, y, z, rx, ry, rz, i + l, dt);
      lane[l] = d2 > lane[l] ? d2 : lane[l];
    }
  double worst = 0;
  for (; i < end; ++i) {
    if constexpr (Second) half_kick<Rotation>(a, i, 0.5 * dt);
    worst = std::max(worst, kick_drift<Rotation>(a, x, y, z, rx, ry, rz, i, dt));
  }
  for (double w : lane)
    worst = std::max(worst, w);
  return worst;
}

template <bool Second>
double first_half(ParticleStore& s, double dt, bool rotation, const std::vector<double>& rx,
                  const std::vector<double>& ry, const std::vector<double>& rz,
                  const RowSplit& split) {
  const std::size_t n = s.size();
  double worst = 0;
  const int threads = RowSplit::threads(n);
#pragma omp parallel num_threads(threads) reduction(max : worst) if (threads > 1)
  {
    const auto [begin, end] =
        split.rows(n, std::size_t(omp_get_thread_num()), std::size_t(omp_get_num_threads()));
    worst = rotation ? first_half_rows<true, Second>(s, dt, rx, ry, rz, begin, end)
                     : first_half_rows<false, Second>(s, dt, rx, ry, rz, begin, end);
  }
  return worst;
}
} // namespace

double verlet_first_half(ParticleStore& s, double dt, bool rotation, const std::vector<double>& rx,
                         const std::vector<double>& ry, const std::vector<double>& rz,
                         const RowSplit& split) {
  return first_half<false>(s, dt, rotation, rx, ry, rz, split);
}

double verlet_second_then_first(ParticleStore& s, double dt, bool rotation,
                                const std::vector<double>& rx, const std::vector<double>& ry,
                                const std::vector<double>& rz, const RowSplit& split) {
  return first_half<true>(s, dt, rotation, rx, ry, rz, split);
}

void verlet_second_half(ParticleStore& s, double dt, bool rotation, const RowSplit& split) {
  const std::size_t n = s.size();
  const double half = 0.5 * dt;
  const int threads = RowSplit::threads(n);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    const auto [begin, end] =
        split.rows(n, std::size_t(omp_get_thread_num()), std::size_t(omp_get_num_threads()));
    const KickArrays a(s);
    if (rotation) {
#pragma GCC ivdep
      for (std::size_t i = begin; i < end; ++i)
        half_kick<true>(a, i, half);
    } else {
#pragma GCC ivdep
      for (std::size_t i = begin; i < end; ++i)
        half_kick<false>(a, i, half);
    }
  }
}

} // namespace hf
