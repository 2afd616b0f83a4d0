#include "neighbor/NeighborList.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace hf {

void wrap_periodic(ParticleStore& s, const PeriodicBox& box) {
  const std::size_t n = s.size();
  if (box.periodic_x) {
    const double lx = box.length_x();
    for (std::size_t i = 0; i < n; ++i)
      s.x[i] -= lx * std::floor((s.x[i] - box.x_lo) / lx);
  }
  if (box.periodic_y) {
    const double ly = box.length_y();
    for (std::size_t i = 0; i < n; ++i)
      s.y[i] -= ly * std::floor((s.y[i] - box.y_lo) / ly);
  }
}

namespace {
// Neighbour cell along one axis: returns -1 if outside an open grid; `shift`
// is the periodic image correction applied to x_i - x_j.
inline int neighbour_cell(int c, int offset, int dim, bool periodic, int& shift) {
  int k = c + offset;
  shift = 0;
  if (k < 0) {
    if (!periodic) return -1;
    k += dim;
    shift = 1;
  } else if (k >= dim) {
    if (!periodic) return -1;
    k -= dim;
    shift = -1;
  }
  return k;
}

struct ThreadRows {
  std::vector<std::uint32_t> partner;
  std::vector<std::int8_t> sx, sy;
};
} // namespace

void build_pair_list(const ParticleStore& s, const CellGrid& grid, double skin,
                     const PeriodicBox& box, PairList& out) {
  const std::size_t n = s.size();
  const auto dims = grid.dims();
  const auto& start = grid.cell_start();
  const auto& order = grid.order();
  const double lx = box.length_x(), ly = box.length_y();
  // Along a periodic axis narrower than three cells the 27-cell stencil would
  // visit one cell twice; the scene builder refuses such boxes.
  std::vector<std::uint32_t> row_count(n, 0);
  const int nthreads = omp_get_max_threads();
  std::vector<ThreadRows> rows(nthreads);
  std::vector<std::size_t> first_row(nthreads + 1, n);

  // Raw pointers, hoisted: the pushes into the thread's rows would otherwise
  // make the compiler reload every array's address for each candidate.
  const double *X = s.x.data(), *Y = s.y.data(), *Z = s.z.data(), *R = s.radius.data();
  const ParticleState* state = s.state.data();
  const std::uint32_t *cell_start = start.data(), *members = order.data();
  const bool any_periodic = box.any();

#pragma omp parallel num_threads(nthreads) if (n >= kParallelMin)
  {
    const int t = omp_get_thread_num();
    ThreadRows& local = rows[t];
    bool first = true;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (first) {
        first_row[t] = i;
        first = false;
      }
      const auto c = grid.coords(grid.cell_of(i));
      const bool frozen_i = state[i] == ParticleState::frozen;
      const double xi = X[i], yi = Y[i], zi = Z[i], ri = R[i];
      const std::size_t before = local.partner.size();
      for (int oz = -1; oz <= 1; ++oz) {
        int shz;
        const int cz = neighbour_cell(c[2], oz, dims[2], false, shz);
        if (cz < 0) continue;
        for (int oy = -1; oy <= 1; ++oy) {
          int shy;
          const int cy = neighbour_cell(c[1], oy, dims[1], box.periodic_y, shy);
          if (cy < 0) continue;
          for (int ox = -1; ox <= 1; ++ox) {
            int shx;
            const int cx = neighbour_cell(c[0], ox, dims[0], box.periodic_x, shx);
            if (cx < 0) continue;
            const std::uint32_t cell = grid.cell_index(cx, cy, cz);
            const std::uint32_t end = cell_start[cell + 1];
            // A cell's members are in increasing index order (the counting
            // sort keeps it): skip those up to i, and the cell if all are.
            std::uint32_t m = cell_start[cell];
            if (m == end || members[end - 1] <= i) continue;
            while (members[m] <= i)
              ++m;
            const double sx = shx * lx, sy = shy * ly;
            for (; m < end; ++m) {
              const std::uint32_t j = members[m];
              if (frozen_i && state[j] == ParticleState::frozen) continue;
              const double dx = xi - X[j] + sx;
              const double dy = yi - Y[j] + sy;
              const double dz = zi - Z[j];
              const double cut = ri + R[j] + skin;
              if (dx * dx + dy * dy + dz * dz >= cut * cut) continue;
              local.partner.push_back(j);
              if (any_periodic) {
                local.sx.push_back(static_cast<std::int8_t>(shx));
                local.sy.push_back(static_cast<std::int8_t>(shy));
              }
            }
          }
        }
      }
      row_count[i] = static_cast<std::uint32_t>(local.partner.size() - before);
    }
  }
  out.row_start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    out.row_start[i + 1] = out.row_start[i] + row_count[i];
  const std::size_t pairs = out.row_start[n];
  out.partner.resize(pairs);
  out.shift_x.resize(box.any() ? pairs + kShiftPad : 0);
  out.shift_y.resize(box.any() ? pairs + kShiftPad : 0);
  // Each thread handled a contiguous block of rows: copy it to its place.
  for (int t = 0; t < nthreads; ++t) {
    if (rows[t].partner.empty()) continue;
    const std::size_t at = out.row_start[first_row[t]];
    std::copy(rows[t].partner.begin(), rows[t].partner.end(), out.partner.begin() + at);
    if (box.any()) {
      std::copy(rows[t].sx.begin(), rows[t].sx.end(), out.shift_x.begin() + at);
      std::copy(rows[t].sy.begin(), rows[t].sy.end(), out.shift_y.begin() + at);
    }
  }
}

void build_wall_list(const ParticleStore& s, const std::vector<Plane>& walls, double skin,
                     WallList& out) {
  const std::size_t n = s.size();
  out.row_start.assign(n + 1, 0);
  out.wall.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (s.state[i] == ParticleState::free) {
      for (std::size_t w = 0; w < walls.size(); ++w) {
        const Plane& p = walls[w];
        const double d = (s.x[i] - p.point.x()) * p.normal.x() +
                         (s.y[i] - p.point.y()) * p.normal.y() +
                         (s.z[i] - p.point.z()) * p.normal.z();
        if (d < s.radius[i] + skin) out.wall.push_back(static_cast<std::uint16_t>(w));
      }
    }
    out.row_start[i + 1] = static_cast<std::uint32_t>(out.wall.size());
  }
}

double max_displacement_sq(const ParticleStore& s, const std::vector<double>& rx,
                           const std::vector<double>& ry, const std::vector<double>& rz) {
  double best = 0;
  const std::size_t n = s.size();
#pragma omp parallel for schedule(static) reduction(max : best) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = s.x[i] - rx[i], dy = s.y[i] - ry[i], dz = s.z[i] - rz[i];
    best = std::max(best, dx * dx + dy * dy + dz * dz);
  }
  return best;
}

} // namespace hf
