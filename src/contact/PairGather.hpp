#pragma once
// Stage 1b of the pair pass (contact/ContactForcePass.hpp): for each contact
// the row test found (contact/RowTest.hpp), its geometry again, its
// kinematics and its history, into the block's lanes (contact/PairBlock.hpp).
//
// Two versions: one contact at a time, and four at a time with AVX2 for the
// laws without a rolling role. The four-wide one loads each grain's packed
// records whole (GrainPos, GrainMotion), forms the pair's differences and sums
// in those records' layout, and transposes four contacts' records into the
// lanes: the same IEEE operations on the same numbers as the one at a time
// (dx = x_lo - x_hi [+ shift L], rsq = (dx dx + dy dy) + dz dz, sum_r =
// R_lo + R_hi, s = R_lo w_lo + R_hi w_hi; FP contraction is off), so both fill
// the block alike (tests/unit/PairGatherTest.cpp).
#include "contact/PairBlock.hpp"
#include "contact/RowTest.hpp"
#include "contact/Simd4.hpp"
#include "neighbor/NeighborList.hpp"

#include <cstddef>
#include <cstdint>

namespace hf {

// Contact c of the block, one at a time: its lo, hi and entry are set.
// Hist: the pass's history storage, double, or float in mixed precision
// (docs/precision.md); the lanes are double either way.
template <class Law, bool Periodic, class Hist>
inline void gather_contact(const GrainPos* __restrict pos, const GrainMotion* __restrict motion,
                           const PairList& pl, double lx, double ly, int c,
                           const Hist* __restrict history, const PairLanes<Law>& b) {
  constexpr int H = Law::history_size;
  const std::uint32_t k = b.entry[c], i = b.lo[c], j = b.hi[c];
  const GrainPos& pi = pos[i];
  const GrainPos& pj = pos[j];
  const PairOffset d = pair_offset<Periodic>(pi, pj, pl, k, lx, ly);
  b.dx[c] = d.dx;
  b.dy[c] = d.dy;
  b.dz[c] = d.dz;
  b.rsq[c] = d.rsq();
  b.sum_r[c] = pi.r + pj.r;
  const GrainMotion& gi = motion[i];
  const GrainMotion& gj = motion[j];
  b.vrx[c] = gi.vx - gj.vx;
  b.vry[c] = gi.vy - gj.vy;
  b.vrz[c] = gi.vz - gj.vz;
  b.inv_mass_sum[c] = gi.inv_m + gj.inv_m;
  if constexpr (Law::has_tangential) {
    b.sx[c] = pi.r * gi.wx + pj.r * gj.wx;
    b.sy[c] = pi.r * gi.wy + pj.r * gj.wy;
    b.sz[c] = pi.r * gi.wz + pj.r * gj.wz;
  }
  if constexpr (Law::needs_r_eff) {
    b.r_lo[c] = pi.r;
    b.r_hi[c] = pj.r;
  }
  if constexpr (Law::has_rolling) {
    b.wrx[c] = gi.wx - gj.wx;
    b.wry[c] = gi.wy - gj.wy;
    b.wrz[c] = gi.wz - gj.wz;
    b.inv_inertia_sum[c] = gi.inv_i + gj.inv_i;
  }
  if constexpr (H > 0)
    for (int q = 0; q < H; ++q)
      b.history[q][c] = history[std::size_t(k) * H + q];
}

#ifdef HF_SIMD4
namespace pair_gather {

// One contact's three records in the layout of GrainPos and GrainMotion:
// (dx, dy, dz, sum_r), (vrx, vry, vrz, inv_mass_sum) and (sx, sy, sz, -).
struct ContactRecords {
  __m256d geometry, velocity, surface;
};

template <bool Tangential>
inline ContactRecords contact_records(const GrainPos* __restrict pos,
                                      const GrainMotion* __restrict motion, std::uint32_t i,
                                      std::uint32_t j) {
  const __m256d pi = _mm256_load_pd(&pos[i].x), pj = _mm256_load_pd(&pos[j].x);
  const __m256d vi = _mm256_load_pd(&motion[i].vx), vj = _mm256_load_pd(&motion[j].vx);
  ContactRecords r;
  // Differences in x, y, z (and v); the sum in the fourth lane (R, 1/m).
  r.geometry = _mm256_blend_pd(_mm256_sub_pd(pi, pj), _mm256_add_pd(pi, pj), 0x8);
  r.velocity = _mm256_blend_pd(_mm256_sub_pd(vi, vj), _mm256_add_pd(vi, vj), 0x8);
  if constexpr (Tangential) {
    const __m256d wi = _mm256_load_pd(&motion[i].wx), wj = _mm256_load_pd(&motion[j].wx);
    const __m256d ri = _mm256_permute4x64_pd(pi, 0xff), rj = _mm256_permute4x64_pd(pj, 0xff);
    r.surface = _mm256_add_pd(_mm256_mul_pd(ri, wi), _mm256_mul_pd(rj, wj));
  }
  return r;
}

} // namespace pair_gather

// Contacts c .. c+3 of the block, four at a time (a law without a rolling
// role). Every lane's lo, hi and entry must name a grain and a pair, also past
// the block's count; the lanes are written up to c+3.
template <class Law, bool Periodic, class Hist>
inline void gather_four(const GrainPos* __restrict pos, const GrainMotion* __restrict motion,
                        const PairList& pl, double lx, double ly, int c,
                        const Hist* __restrict history, const PairLanes<Law>& b) {
  static_assert(!Law::has_rolling, "the four-wide gather has no rolling lanes");
  constexpr int H = Law::history_size;
  constexpr bool T = Law::has_tangential;
  using pair_gather::ContactRecords;
  ContactRecords r0 = pair_gather::contact_records<T>(pos, motion, b.lo[c], b.hi[c]);
  ContactRecords r1 = pair_gather::contact_records<T>(pos, motion, b.lo[c + 1], b.hi[c + 1]);
  ContactRecords r2 = pair_gather::contact_records<T>(pos, motion, b.lo[c + 2], b.hi[c + 2]);
  ContactRecords r3 = pair_gather::contact_records<T>(pos, motion, b.lo[c + 3], b.hi[c + 3]);
  simd4::transpose(r0.geometry, r1.geometry, r2.geometry, r3.geometry);
  __m256d dx = r0.geometry, dy = r1.geometry;
  const __m256d dz = r2.geometry;
  if constexpr (Periodic) {
    const std::int8_t* sx = pl.shift_x.data();
    const std::int8_t* sy = pl.shift_y.data();
    const std::uint32_t* k = b.entry + c;
    const __m256d shx = _mm256_setr_pd(sx[k[0]], sx[k[1]], sx[k[2]], sx[k[3]]);
    const __m256d shy = _mm256_setr_pd(sy[k[0]], sy[k[1]], sy[k[2]], sy[k[3]]);
    dx = _mm256_add_pd(dx, _mm256_mul_pd(shx, _mm256_set1_pd(lx)));
    dy = _mm256_add_pd(dy, _mm256_mul_pd(shy, _mm256_set1_pd(ly)));
  }
  _mm256_storeu_pd(b.dx + c, dx);
  _mm256_storeu_pd(b.dy + c, dy);
  _mm256_storeu_pd(b.dz + c, dz);
  _mm256_storeu_pd(b.rsq + c,
                   _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                 _mm256_mul_pd(dz, dz)));
  _mm256_storeu_pd(b.sum_r + c, r3.geometry);
  simd4::transpose(r0.velocity, r1.velocity, r2.velocity, r3.velocity);
  _mm256_storeu_pd(b.vrx + c, r0.velocity);
  _mm256_storeu_pd(b.vry + c, r1.velocity);
  _mm256_storeu_pd(b.vrz + c, r2.velocity);
  _mm256_storeu_pd(b.inv_mass_sum + c, r3.velocity);
  if constexpr (T) {
    simd4::transpose(r0.surface, r1.surface, r2.surface, r3.surface);
    _mm256_storeu_pd(b.sx + c, r0.surface);
    _mm256_storeu_pd(b.sy + c, r1.surface);
    _mm256_storeu_pd(b.sz + c, r2.surface);
  }
  if constexpr (Law::needs_r_eff)
    for (int l = 0; l < 4; ++l) {
      b.r_lo[c + l] = pos[b.lo[c + l]].r;
      b.r_hi[c + l] = pos[b.hi[c + l]].r;
    }
  if constexpr (H > 0)
    for (int l = 0; l < 4; ++l)
      for (int q = 0; q < H; ++q)
        b.history[q][c + l] = history[std::size_t(b.entry[c + l]) * H + q];
}
#endif

} // namespace hf
