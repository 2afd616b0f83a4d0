#pragma once
// The candidate test of contact/RowTest.hpp, eight pairs at a time with
// AVX-512 (F, VL, BW and VPOPCNTDQ, as in x86-64-v4 plus VPOPCNTDQ: Zen 4 and
// later, Ice Lake and later), for builds whose -march has them. It fills the
// block exactly as test_pairs_avx2 and test_row_scalar do: each lane does
// the same IEEE operations in the same order (dx = x_i - x_j [+ shift L],
// rsq = (dx dx + dy dy) + dz dz, touching if rsq < (R_i + R_j)^2; FP
// contraction is off), so results do not depend on which version runs
// (tests/unit/RowTestTest.cpp).
//
// What the wider registers buy: the partners are one masked load, the
// arithmetic and the transposes serve eight pairs, and the touching lanes are
// packed by the compress instruction instead of a shuffle table. The grains'
// records are loaded one by one and transposed, not gathered: with vgatherdpd
// the whole run was x0.84 on the peers' incline (Zen 5), this way x1.06
// (docs/performance-levers.md). It writes eight lanes of entry, lo and slot
// at `count` while count + 8 fits the block, and reads and writes touching[]
// and the image shifts eight bytes at a time (kRowTestPad and kShiftPad
// bytes to spare).
#include "contact/RowTest.hpp"

#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__) &&                      \
    defined(__AVX512VPOPCNTDQ__) && defined(HF_SIMD4)
#define HF_SIMD8 1

// GCC 12's AVX-512 intrinsics start many results from _mm512_undefined_*,
// which -Wmaybe-uninitialized flags once they are inlined here (and, with
// the sanitizers' instrumentation, -Wuninitialized: the asan preset).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
namespace hf {
namespace row_test {
// The records (x, y, z, r) of grains g[0..8) as four registers of eight lanes.
inline void load_transposed(const double* pos, const std::uint32_t* g, __m512d& x, __m512d& y,
                            __m512d& z, __m512d& r) {
  const auto two = [&](int l) { // records l and l + 4, one per half
    return _mm512_maskz_insertf64x4(
        0xff, _mm512_zextpd256_pd512(_mm256_load_pd(pos + 4 * std::size_t(g[l]))),
        _mm256_load_pd(pos + 4 * std::size_t(g[l + 4])), 1);
  };
  const __m512d a0 = two(0), a1 = two(1), a2 = two(2), a3 = two(3);
  // (x0 x1 z0 z1 | x4 x5 z4 z5), (y0 y1 r0 r1 | ...), the same for 2, 3, 6, 7
  const __m512d t0 = _mm512_unpacklo_pd(a0, a1), t1 = _mm512_unpackhi_pd(a0, a1),
                t2 = _mm512_unpacklo_pd(a2, a3), t3 = _mm512_unpackhi_pd(a2, a3);
  const __m512i even = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13),
                odd = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  x = _mm512_permutex2var_pd(t0, even, t2);
  z = _mm512_permutex2var_pd(t0, odd, t2);
  y = _mm512_permutex2var_pd(t1, even, t3);
  r = _mm512_permutex2var_pd(t1, odd, t3);
}
} // namespace row_test

// Pairs [k, k_end) of the list, eight at a time, until the block has no room
// for eight more; k, r and cross then say where it stopped (as test_pairs_avx2).
// One function of about 90 lines, on purpose: the whole loop is one
// kernel whose vector state stays in registers from one chunk to the next.
template <bool Periodic, int B, int H>
inline int test_pairs_avx512(const RowTestIn& in, const PairRows& rows, std::uint32_t& k,
                             std::uint32_t k_end, std::int32_t& r, std::uint32_t& cross,
                             const RowTestOut& out, int count, int capacity) {
  const double* __restrict pos = &in.pos[0].x; // x, y, z, r of grain i at pos[4 i ...]
  const PairList& pl = *in.pl;
  std::uint32_t* __restrict entry = out.entry;
  std::uint32_t* __restrict lo = out.lo;
  std::uint32_t* __restrict slot = out.slot;
  std::uint8_t* __restrict touching = out.touching;
  const std::uint8_t* first = rows.first.data();
  const int* row_of = reinterpret_cast<const int*>(rows.row.data());
  const std::uint32_t* partner = pl.partner.data();
  const __m256i last_in_group = _mm256_set1_epi32(static_cast<int>(in.group_end) - 1);
  const __m256i none = _mm256_set1_epi32(static_cast<int>(in.in_group));
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  // Lane l keeps the bits up to and including l, or those below l.
  const __m256i up_to = _mm256_setr_epi32(1, 3, 7, 15, 31, 63, 127, 255);
  const __m256i below = _mm256_setr_epi32(0, 1, 3, 7, 15, 31, 63, 127);
  const __m512d lx = _mm512_set1_pd(in.lx), ly = _mm512_set1_pd(in.ly);
  constexpr std::uint64_t kByteLsb = 0x0101010101010101ull;
  for (; k < k_end && count + 8 <= capacity; k += 8) {
    const unsigned valid = (1u << std::min<std::uint32_t>(8, k_end - k)) - 1;
    const __m256i js = _mm256_maskz_loadu_epi32(static_cast<__mmask8>(valid), partner + k);
    // Each lane's row: the rows begun up to it (bit k of `first`) counted on
    // from r; a lane past the run repeats the last one's.
    std::uint32_t bits;
    std::memcpy(&bits, first + (k >> 3), 4);
    const unsigned begun = (bits >> (k & 7)) & valid;
    const __m256i begun_up_to =
        _mm256_popcnt_epi32(_mm256_and_si256(_mm256_set1_epi32(static_cast<int>(begun)), up_to));
    alignas(32) std::int32_t at[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(at),
                       _mm256_add_epi32(_mm256_set1_epi32(r), begun_up_to));
    alignas(32) std::uint32_t i_of[8], j_of[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(j_of), js);
    for (int l = 0; l < 8; ++l)
      i_of[l] = static_cast<std::uint32_t>(row_of[at[l]]);
    const __m256i is = _mm256_load_si256(reinterpret_cast<const __m256i*>(i_of));
    r += __builtin_popcount(begun);
    __m512d xi, yi, zi, ri, xj, yj, zj, rj;
    row_test::load_transposed(pos, i_of, xi, yi, zi, ri);
    row_test::load_transposed(pos, j_of, xj, yj, zj, rj);
    __m512d dx = _mm512_sub_pd(xi, xj), dy = _mm512_sub_pd(yi, yj);
    if constexpr (Periodic) {
      // The eight pairs' image shifts, eight bytes at once (kShiftPad to spare).
      const auto shifts = [k](const std::vector<std::int8_t>& v) {
        std::int64_t eight;
        std::memcpy(&eight, v.data() + k, 8);
        return _mm512_cvtepi32_pd(_mm256_cvtepi8_epi32(_mm_cvtsi64_si128(eight)));
      };
      dx = _mm512_add_pd(dx, _mm512_mul_pd(shifts(pl.shift_x), lx));
      dy = _mm512_add_pd(dy, _mm512_mul_pd(shifts(pl.shift_y), ly));
    }
    const __m512d dz = _mm512_sub_pd(zi, zj);
    const __m512d rsq = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                      _mm512_mul_pd(dz, dz));
    const __m512d sum_r = _mm512_add_pd(ri, rj);
    const unsigned touches =
        static_cast<unsigned>(_mm512_cmp_pd_mask(rsq, _mm512_mul_pd(sum_r, sum_r), _CMP_LT_OQ)) &
        valid;
    // Cross-group pairs (j >= group_end) take the next slots in list order.
    const unsigned cross_mask =
        static_cast<unsigned>(_mm256_cmpgt_epi32_mask(js, last_in_group)) & valid;
    const __m256i cross_below = _mm256_popcnt_epi32(
        _mm256_and_si256(_mm256_set1_epi32(static_cast<int>(cross_mask)), below));
    const __m256i slots = _mm256_mask_blend_epi32(
        static_cast<__mmask8>(cross_mask), none,
        _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(cross)), cross_below));
    cross += static_cast<std::uint32_t>(__builtin_popcount(cross_mask));
    // The touching flags of the eight pairs (bytes past the run are kept).
    std::uint64_t flags;
    std::memcpy(&flags, touching + k, 8);
    const unsigned was = static_cast<unsigned>(_pext_u64(flags, kByteLsb));
    const std::uint64_t valid_bytes = _pdep_u64(valid, kByteLsb) * 0xffu;
    flags = (flags & ~valid_bytes) | _pdep_u64(touches, kByteLsb);
    std::memcpy(touching + k, &flags, 8);
    if (unsigned broke = was & ~touches & valid) { // rare: contacts just broke
      alignas(32) std::uint32_t slot_of[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(slot_of), slots);
      forget_contacts<B, H>(out, k, broke, slot_of, in.in_group);
    }
    // The touching lanes, packed to the front, at `count`.
    const __mmask8 keep = static_cast<__mmask8>(touches);
    const __m256i entries = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), lanes);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(entry + count),
                        _mm256_maskz_compress_epi32(keep, entries));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(slot + count),
                        _mm256_maskz_compress_epi32(keep, slots));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(lo + count),
                        _mm256_maskz_compress_epi32(keep, is));
    count += __builtin_popcount(touches);
  }
  return count;
}

} // namespace hf
#pragma GCC diagnostic pop
#endif
