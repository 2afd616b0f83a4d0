#include "observe/CoarseGrain.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hf {

LucyKernel2D LucyKernel2D::of_width(double w) {
  return {w * std::sqrt(56.0 / 5.0)};
}

double LucyKernel2D::width() const {
  return c * std::sqrt(5.0 / 56.0);
}

double LucyKernel2D::operator()(double r2) const {
  if (r2 >= c * c) return 0.0;
  const double q = std::sqrt(r2) / c;
  const double a = 1.0 - q;
  return 5.0 / (std::numbers::pi * c * c) * (1.0 + 3.0 * q) * a * a * a;
}

double CgFields::speed(std::size_t n) const {
  return std::sqrt(vx[n] * vx[n] + vy[n] * vy[n] + vz[n] * vz[n]);
}

namespace {

// The free grains by column of the grid (a counting sort on x): column b's
// nodes can only be reached by grains whose column is within `reach` of b.
struct ColumnIndex {
  std::vector<std::size_t> start; // grains of column b: order[start[b] .. start[b + 1])
  std::vector<std::size_t> order;
  long reach = 0;
};

ColumnIndex index_columns(const ParticleStore& s, const CgGrid& g, double c) {
  ColumnIndex ix;
  ix.reach = long(std::ceil(c / g.dx)) + 1;
  const auto column = [&](std::size_t i) {
    return std::size_t(std::clamp(std::floor((s.x[i] - g.x0) / g.dx), -1.0, double(g.nx)) + 1);
  };
  ix.start.assign(g.nx + 3, 0); // columns -1 .. nx, shifted by one
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.state[i] == ParticleState::free) ++ix.start[column(i) + 1];
  for (std::size_t b = 1; b < ix.start.size(); ++b)
    ix.start[b] += ix.start[b - 1];
  ix.order.resize(ix.start.back());
  std::vector<std::size_t> fill(ix.start.begin(), ix.start.end() - 1);
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.state[i] == ParticleState::free) ix.order[fill[column(i)]++] = i;
  return ix;
}

// Calls f(i, ex) for each free grain i whose kernel reaches column b
// (|ex| < c, ex = x_b - x_i), and for each grain's mirror image in the wall.
// The grains come in a fixed order (by column, then by index), so every
// node's sums are the same whichever thread computes the column.
template <class F>
void for_column(const ParticleStore& s, const CgGrid& g, const CgOptions& o, const ColumnIndex& ix,
                std::size_t b, F&& f) {
  const double c = o.kernel.c, xb = g.x(b);
  auto visit = [&](std::size_t i, double xi) {
    const double ex = xb - xi;
    if (std::abs(ex) < c) f(i, ex);
  };
  const long lo = std::max(0L, long(b) + 1 - ix.reach);
  const long hi = std::min(long(ix.start.size()) - 2, long(b) + 1 + ix.reach);
  for (long q = lo; q <= hi; ++q)
    for (std::size_t n = ix.start[std::size_t(q)]; n < ix.start[std::size_t(q) + 1]; ++n)
      visit(ix.order[n], s.x[ix.order[n]]);
  if (!o.mirror_x) return;
  // Only grains within c of the wall have an image; they are in the columns
  // around the wall's, so only those are read (in the same order as all
  // would be: the sums do not change). Over every grain for every column,
  // this loop was a fifth of the fields' cost in the paper's channel.
  const double wall = *o.mirror_x;
  const long wall_col = long(std::floor((wall - g.x0) / g.dx)) + 1; // shifted as in index_columns
  const long q_lo = std::max(0L, wall_col - ix.reach);
  const long q_hi = std::min(long(ix.start.size()) - 2, wall_col + ix.reach);
  if (q_lo > q_hi) return;
  for (std::size_t n = ix.start[std::size_t(q_lo)]; n < ix.start[std::size_t(q_hi) + 1]; ++n) {
    const std::size_t i = ix.order[n];
    if (std::abs(s.x[i] - wall) < c) visit(i, 2.0 * wall - s.x[i]);
  }
}

// The nodes k_lo .. k_hi of a column within c of height z in z.
struct NodeSpan {
  long lo = 0, hi = -1;
};
NodeSpan nodes_within(const CgGrid& g, double z, double c) {
  return {std::max(0L, long(std::ceil((z - c - g.z0) / g.dz - 0.5))),
          std::min(long(g.nz) - 1, long(std::floor((z + c - g.z0) / g.dz - 0.5)))};
}

// Calls f(node, phi, i) for the nodes of column b that grain i (or its
// image, ex away in x) reaches with phi > 0.
template <class F>
void for_nodes(const ParticleStore& s, const CgGrid& g, const LucyKernel2D& kernel, std::size_t b,
               std::size_t i, double ex, F&& f) {
  const NodeSpan k = nodes_within(g, s.z[i], kernel.c);
  for (long n = k.lo; n <= k.hi; ++n) {
    const double ez = g.z(std::size_t(n)) - s.z[i];
    const double phi = kernel(ex * ex + ez * ez);
    if (phi > 0) f(g.at(b, std::size_t(n)), phi, i);
  }
}
// V interpolated bilinearly at (x, z) from the nodes around it [m/s].
void velocity_at(const CgFields& f, double x, double z, double v[3]) {
  const CgGrid& g = f.grid;
  const double fb = std::clamp((x - g.x0) / g.dx - 0.5, 0.0, double(g.nx - 1));
  const double fk = std::clamp((z - g.z0) / g.dz - 0.5, 0.0, double(g.nz - 1));
  const auto b0 = std::min(std::size_t(fb), g.nx > 1 ? g.nx - 2 : 0);
  const auto k0 = std::min(std::size_t(fk), g.nz > 1 ? g.nz - 2 : 0);
  const double ab = g.nx > 1 ? fb - double(b0) : 0, ak = g.nz > 1 ? fk - double(k0) : 0;
  const std::size_t b1 = std::min(b0 + 1, g.nx - 1), k1 = std::min(k0 + 1, g.nz - 1);
  const std::vector<double>* comp[3] = {&f.vx, &f.vy, &f.vz};
  for (int a = 0; a < 3; ++a) {
    const auto& c = *comp[a];
    v[a] = (1 - ab) * ((1 - ak) * c[g.at(b0, k0)] + ak * c[g.at(b0, k1)]) +
           ab * ((1 - ak) * c[g.at(b1, k0)] + ak * c[g.at(b1, k1)]);
  }
}

// s_ab = -sum_i m_i v'_ia v'_ib phi / W, v'_i = v_i - V(r_i) (a second pass:
// V must be known everywhere first).
void add_kinetic_stress(const ParticleStore& s, const CgOptions& o, const ColumnIndex& ix,
                        CgFields& f) {
  const std::size_t n = f.grid.nx * f.grid.nz;
  f.sxx.assign(n, 0.0);
  f.sxz.assign(n, 0.0);
  f.szz.assign(n, 0.0);
  std::vector<double> ux(s.size(), 0.0), uz(s.size(), 0.0);
  for (std::size_t i : ix.order) {
    double v[3];
    velocity_at(f, s.x[i], s.z[i], v);
    ux[i] = s.vx[i] - v[0];
    uz[i] = s.vz[i] - v[2];
  }
  const double inv_gap = 1.0 / o.gap;
  const long nx = long(f.grid.nx);
#pragma omp parallel for schedule(static) if (s.size() >= kParallelMin)
  for (long b = 0; b < nx; ++b)
    for_column(s, f.grid, o, ix, std::size_t(b), [&](std::size_t i, double ex) {
      for_nodes(s, f.grid, o.kernel, std::size_t(b), i, ex,
                [&](std::size_t node, double phi, std::size_t) {
                  const double w = s.mass[i] * phi * inv_gap; // [kg/m^3]
                  f.sxx[node] -= w * ux[i] * ux[i];
                  f.sxz[node] -= w * ux[i] * uz[i];
                  f.szz[node] -= w * uz[i] * uz[i];
                });
    });
}

// Grain i's (or its image's) share of the volume, mass and momentum sums at
// the nodes of column b. The loop over the column's nodes has no branch, so
// it runs in SIMD lanes; a node beyond c gets phi = 0 and so adds +0, and
// each node's sum still takes the grains in the same order: the fields are
// the same bit for bit as with one node at a time (and 2.7 times faster on
// the paper's channel, session 20). Each product keeps its factors' order.
void add_grain(const ParticleStore& s, const CgGrid& g, const CgOptions& o, std::size_t i,
               double ex, std::size_t b, CgFields& f) {
  const double c = o.kernel.c, z = s.z[i];
  const double norm = 5.0 / (std::numbers::pi * c * c); // as LucyKernel2D [1/m^2]
  const double inv_gap = 1.0 / o.gap;                   // [1/m]
  const double r = s.radius[i], m = s.mass[i];
  const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r; // [m^3]
  const double mvx = m * s.vx[i], mvy = m * s.vy[i], mvz = m * s.vz[i];
  const NodeSpan k = nodes_within(g, z, c);
  const double z0 = g.z0, dz = g.dz; // locals: the stores below cannot alias them
  const std::size_t at = g.at(b, 0);
  double* __restrict nu = f.nu.data() + at;
  double* __restrict rho = f.rho.data() + at;
  double* __restrict px = f.vx.data() + at; // momentum for now
  double* __restrict py = f.vy.data() + at;
  double* __restrict pz = f.vz.data() + at;
  for (long n = k.lo; n <= k.hi; ++n) {
    const double ez = (z0 + (double(n) + 0.5) * dz) - z; // as CgGrid::z
    const double r2 = ex * ex + ez * ez;
    // Beyond c, q >= 1 (sqrt(fl(c^2)) = c), so a = max(1 - q, 0) = 0 gives
    // phi = 0 exactly where LucyKernel2D returns 0, and its value elsewhere.
    const double q = std::sqrt(r2) / c, a = std::max(1.0 - q, 0.0);
    const double phi = norm * (1.0 + 3.0 * q) * a * a * a;
    const double w = phi * inv_gap; // [1/m^3]
    nu[n] += volume * w;
    rho[n] += m * w;
    px[n] += mvx * w;
    py[n] += mvy * w;
    pz[n] += mvz * w;
  }
}

} // namespace

CgFields coarse_grain(const ParticleStore& s, const CgGrid& grid, const CgOptions& o) {
  CgFields f;
  f.grid = grid;
  f.cutoff = o.kernel.c;
  const std::size_t n = grid.nx * grid.nz;
  f.nu.assign(n, 0.0);
  f.rho.assign(n, 0.0);
  f.vx.assign(n, 0.0);
  f.vy.assign(n, 0.0);
  f.vz.assign(n, 0.0);
  const ColumnIndex ix = index_columns(s, grid, o.kernel.c);
  const long nx = long(grid.nx);
#pragma omp parallel for schedule(static) if (s.size() >= kParallelMin)
  for (long b = 0; b < nx; ++b) {
    for_column(s, grid, o, ix, std::size_t(b),
               [&](std::size_t i, double ex) { add_grain(s, grid, o, i, ex, std::size_t(b), f); });
    for (std::size_t k = 0; k < grid.nz; ++k) {
      const std::size_t q = grid.at(std::size_t(b), k);
      if (f.rho[q] > 0) {
        f.vx[q] /= f.rho[q];
        f.vy[q] /= f.rho[q];
        f.vz[q] /= f.rho[q];
      }
    }
  }
  if (o.kinetic_stress) add_kinetic_stress(s, o, ix, f);
  return f;
}

} // namespace hf
