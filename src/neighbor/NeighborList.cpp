#include "neighbor/NeighborList.hpp"

#include <omp.h>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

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
  std::vector<std::uint32_t> candidates; // one row's, reused
};

// Appends a cell's members to the row's candidates (buf[0, n) in use): a
// cell holds a few grains, so one masked copy of eight instead of a call to
// memmove, which cost 8 % of a step in the paper's channel (perf).
void append_candidates(const std::uint32_t* from, std::size_t count,
                       std::vector<std::uint32_t>& buf, std::size_t& n) {
  if (buf.size() < n + count + 8) buf.resize(2 * (n + count + 8));
  std::uint32_t* to = buf.data() + n;
#if defined(__AVX512F__) && defined(__AVX512VL__)
  for (std::size_t k = 0; k < count; k += 8) {
    const __mmask8 lanes = count - k >= 8 ? __mmask8(0xff) : __mmask8((1u << (count - k)) - 1);
    _mm256_mask_storeu_epi32(to + k, lanes, _mm256_maskz_loadu_epi32(lanes, from + k));
  }
#else
  for (std::size_t k = 0; k < count; ++k)
    to[k] = from[k];
#endif
  n += count;
}

// The contact-distance test of row i on its candidates j (in order), keeping
// those closer than r_i + r_j + skin: the scalar loop's operations, in its
// order, eight lanes at a time with AVX-512 (FP contraction is off, so each
// lane rounds as the scalar code does and the list is the same, pair for pair).
struct RowTestInput {
  const double *x, *y, *z, *r;
  double xi, yi, zi, ri, skin;
};
void keep_touching(const RowTestInput& in, const std::uint32_t* cand, std::size_t n,
                   std::vector<std::uint32_t>& out) {
  const std::size_t at = out.size();
  out.resize(at + n);
  std::uint32_t* dst = out.data() + at;
  std::size_t k = 0, kept = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
  const __m512d xi = _mm512_set1_pd(in.xi), yi = _mm512_set1_pd(in.yi), zi = _mm512_set1_pd(in.zi),
                ri = _mm512_set1_pd(in.ri), skin = _mm512_set1_pd(in.skin);
  for (; k < n; k += 8) {
    const __mmask8 lanes = n - k >= 8 ? __mmask8(0xff) : __mmask8((1u << (n - k)) - 1);
    const __m256i j = _mm256_maskz_loadu_epi32(lanes, cand + k);
    const __m512d zero = _mm512_setzero_pd();
    const __m512d dx = _mm512_sub_pd(xi, _mm512_mask_i32gather_pd(zero, lanes, j, in.x, 8));
    const __m512d dy = _mm512_sub_pd(yi, _mm512_mask_i32gather_pd(zero, lanes, j, in.y, 8));
    const __m512d dz = _mm512_sub_pd(zi, _mm512_mask_i32gather_pd(zero, lanes, j, in.z, 8));
    const __m512d cut =
        _mm512_add_pd(_mm512_add_pd(ri, _mm512_mask_i32gather_pd(zero, lanes, j, in.r, 8)), skin);
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                     _mm512_mul_pd(dz, dz));
    // Kept unless d2 >= cut^2, as the scalar test (a NaN is kept, as there).
    const __mmask8 keep = _mm512_mask_cmp_pd_mask(lanes, d2, _mm512_mul_pd(cut, cut), _CMP_NGE_UQ);
    _mm256_mask_compressstoreu_epi32(dst + kept, keep, j);
    kept += std::size_t(__builtin_popcount(keep));
  }
#else
  for (; k < n; ++k) {
    const std::uint32_t j = cand[k];
    const double dx = in.xi - in.x[j], dy = in.yi - in.y[j], dz = in.zi - in.z[j];
    const double cut = in.ri + in.r[j] + in.skin;
    if (dx * dx + dy * dy + dz * dz >= cut * cut) continue;
    dst[kept++] = j;
  }
#endif
  out.resize(at + kept);
}
// The threads' rows into one list: row starts from the counts, then each
// thread's contiguous block of rows copied to its place.
void join_rows(const std::vector<ThreadRows>& rows, const std::vector<std::size_t>& first_row,
               const std::vector<std::uint32_t>& row_count, bool periodic, PairList& out) {
  const std::size_t n = row_count.size();
  out.row_start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    out.row_start[i + 1] = out.row_start[i] + row_count[i];
  const std::size_t pairs = out.row_start[n];
  out.partner.resize(pairs);
  out.shift_x.resize(periodic ? pairs + kShiftPad : 0);
  out.shift_y.resize(periodic ? pairs + kShiftPad : 0);
  for (std::size_t t = 0; t < rows.size(); ++t) {
    if (rows[t].partner.empty()) continue;
    const std::size_t at = out.row_start[first_row[t]];
    std::copy(rows[t].partner.begin(), rows[t].partner.end(), out.partner.begin() + at);
    if (periodic) {
      std::copy(rows[t].sx.begin(), rows[t].sx.end(), out.shift_x.begin() + at);
      std::copy(rows[t].sy.begin(), rows[t].sy.end(), out.shift_y.begin() + at);
    }
  }
}
} // namespace

void build_pair_list(const ParticleStore& s, const CellGrid& grid, double skin,
                     const PeriodicBox& box, PairList& out) {
  const std::size_t n = s.size();
  const auto dims = grid.dims();
  const auto& start = grid.cell_start();
  const auto& order = grid.order();
  const double lx = box.length_x(), ly = box.length_y();
  // One function over 80 lines, on purpose: the row loop is the rebuild's
  // hot loop, and its pointers are hoisted once for it (see below).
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
      // Rows of free grains in a box without periodic images take the
      // vector test; the others the scalar loop (frozen pairs are skipped).
      const bool fast = !any_periodic && !frozen_i;
      std::size_t ncand = 0;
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
            if (fast) { // the row's candidates, tested together below
              append_candidates(members + m, end - m, local.candidates, ncand);
              continue;
            }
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
      if (fast)
        keep_touching({X, Y, Z, R, xi, yi, zi, ri, skin}, local.candidates.data(), ncand,
                      local.partner);
      row_count[i] = static_cast<std::uint32_t>(local.partner.size() - before);
    }
  }
  join_rows(rows, first_row, row_count, box.any(), out);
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
