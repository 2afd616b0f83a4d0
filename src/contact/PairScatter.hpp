#pragma once
// Stage 3 of the pair pass (contact/ContactForcePass.hpp): each contact's
// loads, in list order, on the row's grain i (force F, torque
// -(R_i - delta/2) n x F_t plus the rolling torque) and the opposite on the
// partner j, directly if j is in the group, else through its buffer slot.
// n and F_t both change sign for the partner, so n x F_t does not.
//
// The pass adds the loads into one packed record per grain (GrainLoad), so a
// contact reads and writes one or two cache lines per grain, not one per
// component. With AVX2, four contacts' loads are transposed from the block's
// lanes into the records' layout and each contact adds its load with two
// vector operations per grain: the same IEEE additions, in the same order, as
// the one at a time (a + b is computed as a - (-b), the same operation).
#include "contact/PairBlock.hpp"
#include "contact/RowTest.hpp"
#include "contact/Simd4.hpp"

#include <cstddef>
#include <cstdint>

namespace hf {

// A grain's load as the pair pass adds it up: force [N] and, for a law with
// torques, torque [N m]; 48 bytes, so a force and the torque's x are one
// 32-byte access and the torque's y and z a 16-byte one.
template <bool Torque> struct GrainLoad { double fx, fy, fz; };
template <> struct alignas(16) GrainLoad<true> { double fx, fy, fz, tx, ty, tz; };

// Where the scatter writes, and what it needs besides the block.
template <bool Torque> struct ScatterTo {
  GrainLoad<Torque>* load;
  double* buffer; // the cross-group slots, B doubles each
  const GrainPos* pos;
  std::uint32_t in_group; // the slot that means "in the group"
};

// The buffer slot's layout: F on i (3); with a tangential role n x F_t (3) and
// delta/2 (1); with a rolling role its torque on i (3).
template <class Law> struct SlotLayout {
  static constexpr int lever = 6;
  static constexpr int roll = Law::has_tangential ? 7 : 3;
  static constexpr int size = 3 + (Law::has_tangential ? 4 : 0) + (Law::has_rolling ? 3 : 0);
};

// Contact c's load on one of its grains: on the row's grain (OnLo) F and
// the rolling torque, on the partner their opposites; the tangential torque
// -(R - delta/2) n x F_t on both.
template <class Law, bool OnLo>
inline void add_contact_load(const PairBlock<Law>& b, int c, double radius,
                             GrainLoad<Law::produces_torque>& l) {
  const auto add = [](double& to, double v) {
    if constexpr (OnLo)
      to += v;
    else
      to -= v;
  };
  add(l.fx, b.fx[c]);
  add(l.fy, b.fy[c]);
  add(l.fz, b.fz[c]);
  if constexpr (Law::has_tangential) {
    const double lever = radius - 0.5 * b.delta[c]; // [m]
    l.tx -= lever * b.gx[c];
    l.ty -= lever * b.gy[c];
    l.tz -= lever * b.gz[c];
  }
  if constexpr (Law::has_rolling) {
    add(l.tx, b.rx[c]);
    add(l.ty, b.ry[c]);
    add(l.tz, b.rz[c]);
  }
}

// Contact c, one at a time.
template <class Law>
inline void scatter_contact(const PairBlock<Law>& b, int c,
                            const ScatterTo<Law::produces_torque>& to) {
  using L = SlotLayout<Law>;
  const std::uint32_t i = b.lo[c];
  add_contact_load<Law, true>(b, c, to.pos[i].r, to.load[i]);
  if (b.slot[c] == to.in_group) {
    const std::uint32_t j = b.hi[c];
    add_contact_load<Law, false>(b, c, to.pos[j].r, to.load[j]);
    return;
  }
  double* slot = to.buffer + std::size_t(b.slot[c]) * L::size;
  slot[0] = b.fx[c];
  slot[1] = b.fy[c];
  slot[2] = b.fz[c];
  if constexpr (Law::has_tangential) {
    slot[3] = b.gx[c];
    slot[4] = b.gy[c];
    slot[5] = b.gz[c];
    slot[L::lever] = 0.5 * b.delta[c];
  }
  if constexpr (Law::has_rolling) {
    slot[L::roll] = b.rx[c];
    slot[L::roll + 1] = b.ry[c];
    slot[L::roll + 2] = b.rz[c];
  }
}

#ifdef HF_SIMD4
// Contacts c .. c + n - 1 (n <= 4), for a law with a tangential role and no
// rolling one; the block's output lanes are read up to c + 3.
template <class Law>
inline void scatter_four(const PairBlock<Law>& b, int c, int n, const ScatterTo<true>& to) {
  static_assert(Law::has_tangential && !Law::has_rolling);
  static_assert(SlotLayout<Law>::lever == 6 && SlotLayout<Law>::size == 7);
  __m256d f0 = _mm256_loadu_pd(b.fx.data() + c), f1 = _mm256_loadu_pd(b.fy.data() + c),
          f2 = _mm256_loadu_pd(b.fz.data() + c), f3 = _mm256_setzero_pd();
  __m256d g0 = _mm256_loadu_pd(b.gx.data() + c), g1 = _mm256_loadu_pd(b.gy.data() + c),
          g2 = _mm256_loadu_pd(b.gz.data() + c), g3 = _mm256_loadu_pd(b.delta.data() + c);
  // Rows become contacts: (fx, fy, fz, 0) and (gx, gy, gz, delta).
  simd4::transpose(f0, f1, f2, f3);
  simd4::transpose(g0, g1, g2, g3);
  const __m256d force[4] = {f0, f1, f2, f3}, torque[4] = {g0, g1, g2, g3};
  const __m256d sign = _mm256_set1_pd(-0.0), half = _mm256_setr_pd(1.0, 1.0, 1.0, 0.5);
  for (int l = 0; l < n; ++l) {
    const int k = c + l;
    const __m256d f = force[l], g = torque[l];
    const std::uint32_t i = b.lo[k];
    GrainLoad<true>& li = to.load[i];
    // (fx, fy, fz, tx) -= (-F, lever g_x); (ty, tz) -= lever (g_y, g_z).
    const double lever_i = to.pos[i].r - 0.5 * b.delta[k]; // [m]
    const __m256d li_g = _mm256_mul_pd(_mm256_set1_pd(lever_i), g);
    const __m256d sub_i =
        _mm256_blend_pd(_mm256_xor_pd(f, sign), _mm256_permute4x64_pd(li_g, 0x00), 0x8);
    _mm256_storeu_pd(&li.fx, _mm256_sub_pd(_mm256_loadu_pd(&li.fx), sub_i));
    _mm_store_pd(&li.ty, _mm_sub_pd(_mm_load_pd(&li.ty),
                                    _mm256_castpd256_pd128(_mm256_permute4x64_pd(li_g, 0x09))));
    if (b.slot[k] == to.in_group) {
      const std::uint32_t j = b.hi[k];
      GrainLoad<true>& lj = to.load[j];
      const double lever_j = to.pos[j].r - 0.5 * b.delta[k]; // [m]
      const __m256d lj_g = _mm256_mul_pd(_mm256_set1_pd(lever_j), g);
      const __m256d sub_j = _mm256_blend_pd(f, _mm256_permute4x64_pd(lj_g, 0x00), 0x8);
      _mm256_storeu_pd(&lj.fx, _mm256_sub_pd(_mm256_loadu_pd(&lj.fx), sub_j));
      _mm_store_pd(&lj.ty, _mm_sub_pd(_mm_load_pd(&lj.ty),
                                      _mm256_castpd256_pd128(_mm256_permute4x64_pd(lj_g, 0x09))));
      continue;
    }
    // The slot: (fx, fy, fz) then (gx, gy, gz, delta/2), the first store's
    // fourth lane overwritten by the second.
    double* slot = to.buffer + std::size_t(b.slot[k]) * SlotLayout<Law>::size;
    _mm256_storeu_pd(slot, f);
    _mm256_storeu_pd(slot + 3, _mm256_mul_pd(g, half));
  }
}
#endif

} // namespace hf
