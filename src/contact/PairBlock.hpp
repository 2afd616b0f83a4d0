#pragma once
// A block of pair contacts in structure-of-arrays form, so the contact law runs
// as one SIMD loop over contacts (ARCHITECTURE.md, "One step").
//
// The pair pass works in three stages per block of contacts: it gathers every
// touching pair's differences (positions, velocities, surface velocities) and
// history into the block (contact/PairGather.hpp); evaluate_block runs the law
// over the block with contiguous loads and stores only, which the compiler
// vectorises; then each contact's loads go to both grains, or to its buffer
// slot (contact/PairScatter.hpp). The law's operations are the same IEEE
// operations in every lane and in the scalar tail, and FP contraction is off
// (CMakeLists.txt), so the result does not depend on the vector width.
#include "contact/ContactGeom.hpp"

#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace hf {

// One grain's state as the pair pass reads it, copied from the particle store
// at the start of each pass in two packed arrays: the candidate test reads a
// partner's position and radius (32 bytes, two grains to a cache line, one
// aligned AVX2 load), and the gather reads the motion of the pairs that touch
// (one line each), where the store's separate arrays would cost a line per
// quantity.
struct alignas(32) GrainPos {
  double x, y, z, r; // [m]
};
struct alignas(64) GrainMotion {
  double vx, vy, vz, inv_m; // [m/s], [1/kg]
  double wx, wy, wz, inv_i; // [rad/s], [1/(kg m^2)]
};

// Lanes to spare at the end of a block's entry, lo and slot, and of the pair
// pass's touching flags: the row test (contact/RowTest.hpp, RowTestAvx512.hpp)
// reads and writes the flags four or eight at a time.
inline constexpr int kRowTestPad = 8;
// How many contacts ahead the gather prefetches a partner's motion; the
// block's hi has as many lanes to spare, and four more.
inline constexpr int kAhead = 16;

template <class Law> struct PairBlock {
  static constexpr int H = Law::history_size;
  // Every lane array has kRowTestPad lanes to spare: the four-wide row test,
  // gather and scatter (contact/RowTest.hpp, PairGather.hpp, PairScatter.hpp)
  // read or write whole chunks of four.
  explicit PairBlock(int capacity_) : capacity(capacity_) {
    const int lanes = capacity + kRowTestPad;
    for (auto* a : {&dx, &dy, &dz, &rsq, &sum_r, &vrx, &vry, &vrz, &inv_mass_sum, &fx, &fy, &fz})
      a->resize(lanes);
    if constexpr (Law::has_tangential)
      for (auto* a : {&sx, &sy, &sz, &gx, &gy, &gz, &delta})
        a->resize(lanes);
    if constexpr (Law::needs_r_eff)
      for (auto* a : {&r_lo, &r_hi})
        a->resize(lanes);
    if constexpr (Law::has_rolling)
      for (auto* a : {&wrx, &wry, &wrz, &inv_inertia_sum, &rx, &ry, &rz})
        a->resize(lanes);
    if constexpr (Law::per_material) pair_kind.resize(lanes);
    for (auto& a : history)
      a.resize(lanes);
    entry.resize(lanes);
    lo.resize(lanes);
    hi.resize(capacity + kAhead + kRowTestPad);
    slot.resize(lanes);
  }
  int capacity;
  // Stage 1 inputs for the pair (i, j) of the half list, i = lo < j = hi.
  std::vector<double> dx, dy, dz;             // x_lo - x_hi [m]
  std::vector<double> rsq;                    // |x_lo - x_hi|^2 [m^2]
  std::vector<double> sum_r;                  // R_lo + R_hi [m]
  std::vector<double> vrx, vry, vrz;          // v_lo - v_hi [m/s]
  std::vector<double> sx, sy, sz;             // R_lo w_lo + R_hi w_hi [m/s], tangential role only
  std::vector<double> inv_mass_sum;           // 1/m_lo + 1/m_hi [1/kg]
  std::vector<double> wrx, wry, wrz;          // w_lo - w_hi [rad/s], rolling role only
  std::vector<double> r_lo, r_hi;             // radii [m], laws that read R* only
  std::vector<double> inv_inertia_sum;        // 1/I_lo + 1/I_hi [1/(kg m^2)], rolling role only
  std::vector<double> history[H > 0 ? H : 1]; // in and out
  // Stage 2 outputs: force on lo [N], n x F_t [N], overlap [m], rolling torque on lo [N m].
  std::vector<double> fx, fy, fz;
  std::vector<double> gx, gy, gz;
  std::vector<double> delta;
  std::vector<double> rx, ry, rz;
  std::vector<std::uint32_t> entry;     // the contact's pair in the list (its history)
  std::vector<std::uint32_t> lo;        // its row's grain i
  std::vector<std::uint32_t> hi;        // its partner j
  std::vector<std::uint32_t> slot;      // its cross-group buffer slot, or kInGroup
  std::vector<std::uint32_t> pair_kind; // its materials i M + j, laws per material only
};

// Raw pointers into a block for the gather stage, so the compiler keeps them
// in registers (stores through them cannot alias a pointer or the count).
template <class Law> struct PairLanes {
  static constexpr int H = Law::history_size;
  explicit PairLanes(PairBlock<Law>& b)
      : dx(b.dx.data()), dy(b.dy.data()), dz(b.dz.data()), rsq(b.rsq.data()), sum_r(b.sum_r.data()),
        vrx(b.vrx.data()), vry(b.vry.data()), vrz(b.vrz.data()), sx(b.sx.data()), sy(b.sy.data()),
        sz(b.sz.data()), inv_mass_sum(b.inv_mass_sum.data()), wrx(b.wrx.data()), wry(b.wry.data()),
        wrz(b.wrz.data()), r_lo(b.r_lo.data()), r_hi(b.r_hi.data()),
        inv_inertia_sum(b.inv_inertia_sum.data()), entry(b.entry.data()), lo(b.lo.data()),
        hi(b.hi.data()), slot(b.slot.data()) {
    for (int q = 0; q < H; ++q)
      history[q] = b.history[q].data();
  }
  double* __restrict dx, * __restrict dy, * __restrict dz, * __restrict rsq, * __restrict sum_r;
  double* __restrict vrx, * __restrict vry, * __restrict vrz;
  double* __restrict sx, * __restrict sy, * __restrict sz, * __restrict inv_mass_sum;
  double* __restrict wrx, * __restrict wry, * __restrict wrz;
  double* __restrict r_lo, * __restrict r_hi, * __restrict inv_inertia_sum;
  std::uint32_t* __restrict entry, * __restrict lo, * __restrict hi, * __restrict slot;
  double* __restrict history[H > 0 ? H : 1];
};

// Stage 2: the law over the block's first `count` contacts (all of them touch),
// with `params`, or with table[pair_kind] when PerPair (a law per material in
// a scene of several materials). R is the law's arithmetic: double, or float
// in mixed precision (docs/precision.md). The block's lanes are double either
// way (positions and their differences were formed in double by the gather);
// in float each contact's numbers are rounded to float once, and the law runs
// on twice the lanes per vector. There the overlap is formed without
// cancellation, delta = (S^2 - r^2) / (S + r) with S^2 - r^2 in double
// (S = R_lo + R_hi), so that it keeps float's relative precision however
// small it is; forces are summed in double by the scatter.
template <class Law, bool PerPair = false, class R = double>
void evaluate_block(PairBlock<Law>& b, int count, const typename Law::Params& params,
                    const typename Law::Params* table, double dt) {
  constexpr int H = Law::history_size;
  double* __restrict hist[H > 0 ? H : 1];
  for (int q = 0; q < H; ++q)
    hist[q] = b.history[q].data();
  const double* __restrict dx = b.dx.data(), * __restrict dy = b.dy.data(), * __restrict dz = b.dz.data();
  const double* __restrict rsq = b.rsq.data(), * __restrict sum_r = b.sum_r.data();
  const double *__restrict vrx = b.vrx.data(), *__restrict vry = b.vry.data(), *__restrict vrz = b.vrz.data();
  const double* __restrict sx = b.sx.data(), * __restrict sy = b.sy.data(), * __restrict sz = b.sz.data();
  const double* __restrict ims = b.inv_mass_sum.data();
  const double *__restrict wrx = b.wrx.data(), *__restrict wry = b.wry.data(), *__restrict wrz = b.wrz.data();
  const double* __restrict rlo = b.r_lo.data(), * __restrict rhi = b.r_hi.data();
  const double* __restrict iis = b.inv_inertia_sum.data();
  double* __restrict fx = b.fx.data(), * __restrict fy = b.fy.data(), * __restrict fz = b.fz.data();
  double* __restrict gx = b.gx.data(), * __restrict gy = b.gy.data(), * __restrict gz = b.gz.data();
  double* __restrict dl = b.delta.data();
  double* __restrict rx = b.rx.data(), * __restrict ry = b.ry.data(), * __restrict rz = b.rz.data();
  const std::uint32_t* __restrict kind = b.pair_kind.data();
  (void)table, (void)kind; // laws per material only
  const R dt_r = static_cast<R>(dt);
  // The law's loop: checked by scripts/check-vectorised (in CI), as it
  // silently stopped vectorising twice.
#pragma GCC ivdep
  for (int c = 0; c < count; ++c) {
    const R r = std::sqrt(static_cast<R>(rsq[c]));
    const R rinv = R(1) / r;
    BasicContactGeom<R> g;
    g.nx = static_cast<R>(dx[c]) * rinv;
    g.ny = static_cast<R>(dy[c]) * rinv;
    g.nz = static_cast<R>(dz[c]) * rinv;
    if constexpr (std::is_same_v<R, double>)
      g.delta = sum_r[c] - r;
    else
      g.delta = static_cast<R>(sum_r[c] * sum_r[c] - rsq[c]) / (static_cast<R>(sum_r[c]) + r);
    const R ux = static_cast<R>(vrx[c]), uy = static_cast<R>(vry[c]), uz = static_cast<R>(vrz[c]);
    g.vn = ux * g.nx + uy * g.ny + uz * g.nz;
    g.m_eff = R(1) / static_cast<R>(ims[c]);
    g.dt = dt_r;
    if constexpr (Law::has_tangential) {
      // Surface velocity of lo relative to hi at the contact point:
      // v_rel - v_n n + n x (R_lo w_lo + R_hi w_hi) (both radii, not the lever arms).
      const R ax = static_cast<R>(sx[c]), ay = static_cast<R>(sy[c]), az = static_cast<R>(sz[c]);
      g.vtx = ux - g.vn * g.nx + (g.ny * az - g.nz * ay);
      g.vty = uy - g.vn * g.ny + (g.nz * ax - g.nx * az);
      g.vtz = uz - g.vn * g.nz + (g.nx * ay - g.ny * ax);
    }
    if constexpr (Law::needs_r_eff) {
      const R a = static_cast<R>(rlo[c]), e = static_cast<R>(rhi[c]);
      g.r_eff = a * e / (a + e);
    }
    if constexpr (Law::has_rolling) {
      g.wrx = static_cast<R>(wrx[c]);
      g.wry = static_cast<R>(wry[c]);
      g.wrz = static_cast<R>(wrz[c]);
      g.inv_inertia_sum = static_cast<R>(iis[c]);
    }
    R h[H > 0 ? H : 1];
    for (int q = 0; q < H; ++q)
      h[q] = static_cast<R>(hist[q][c]);
    BasicContactForce<R> f;
    if constexpr (PerPair)
      Law::evaluate(g, table[kind[c]], h, f);
    else
      Law::evaluate(g, params, h, f);
    for (int q = 0; q < H; ++q)
      hist[q][c] = h[q];
    fx[c] = f.fx;
    fy[c] = f.fy;
    fz[c] = f.fz;
    if constexpr (Law::has_tangential) {
      gx[c] = f.gx;
      gy[c] = f.gy;
      gz[c] = f.gz;
      dl[c] = g.delta;
    }
    if constexpr (Law::has_rolling) {
      rx[c] = f.rx;
      ry[c] = f.ry;
      rz[c] = f.rz;
    }
  }
}

} // namespace hf
