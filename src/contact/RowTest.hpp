#pragma once
// Stage 1a of the pair pass (contact/ContactForcePass.hpp): the candidate test
// of one row of the half pair list, without a branch on which pairs touch (a
// coin toss in a dense packing). Each touching pair's entry, row and buffer
// slot go into the block at `count`, which advances only for them (the gather
// works their geometry out again). touching[k] says whether pair k touched at
// its last step: a contact that broke forgets its history and zeroes its
// buffer slot, if it has one; a pair that stays apart writes nothing. A pair
// whose partner is in a later group (j >= group_end) takes the next buffer
// slot, `cross`, in list order.
//
// Two versions: one row, one pair at a time, and four pairs at a time with
// AVX2 (x86-64-v3) over a run of pairs that spans rows (each lane finds its
// row through PairRows); contact/RowTestAvx512.hpp has a third, eight at a
// time, for AVX-512 builds. All do the same IEEE operations in the same order
// (dx = x_i - x_j [+ shift L], rsq = (dx dx + dy dy) + dz dz, touching if
// rsq < (R_i + R_j)^2; FP contraction is off), so they find the same contacts
// and fill the block alike (tests/unit/RowTestTest.cpp): results do not
// depend on which runs. The AVX2 one writes four lanes of entry, lo and slot
// per chunk of four pairs and advances count by those that touch (a compress
// through a shuffle table), so the block's arrays have kRowTestPad lanes to
// spare (contact/PairBlock.hpp); it reads and writes touching[] four bytes at
// a time, so that has as many.
#include "contact/PairBlock.hpp"
#include "contact/Simd4.hpp"
#include "neighbor/NeighborList.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

namespace hf {

// What the row test reads: the packed grains, the list, the periodic box's
// lengths [m] (if any), the group's end and the slot that means "in the group".
struct RowTestIn {
  const GrainPos* pos;
  const PairList* pl;
  double lx, ly;
  std::uint32_t group_end, in_group;
};

// Where the row test writes: the block's lanes and the pass's state per pair.
struct RowTestOut {
  std::uint32_t* entry; // the contact's pair in the list
  std::uint32_t* lo;    // its row
  std::uint32_t* slot;  // its buffer slot, or in_group
  std::uint8_t* touching;
  double* history;  // H per pair, or null when the history is float:
  float* history_f; // H per pair in mixed precision (docs/precision.md)
  double* buffer;   // B per cross-group pair
};

// Which row each pair of the list is in, for the four-wide test that runs
// across rows: bit k of `first` (LSB first) is set if pair k is the first of
// its row, and `row` lists the rows that have pairs, in order. Both have room
// to spare for reads four pairs past the end.
struct PairRows {
  std::vector<std::uint8_t> first;
  std::vector<std::uint32_t> row;
  // Rows [0, n) of the list; before[g] = (rows with pairs before row
  // group_first[g]) - 1, the r at which the test starts on that row.
  void index(const PairList& pl, const std::vector<std::size_t>& group_first,
             std::vector<std::int32_t>& before) {
    const std::size_t n = pl.row_start.size() - 1;
    first.assign(pl.pairs() / 8 + 8, 0);
    row.clear();
    before.assign(group_first.size(), -1);
    std::size_t g = 0;
    for (std::size_t i = 0; i < n; ++i) {
      for (; g < group_first.size() && group_first[g] <= i; ++g)
        before[g] = static_cast<std::int32_t>(row.size()) - 1;
      const std::uint32_t k = pl.row_start[i];
      if (k == pl.row_start[i + 1]) continue;
      first[k >> 3] = static_cast<std::uint8_t>(first[k >> 3] | 1u << (k & 7));
      row.push_back(static_cast<std::uint32_t>(i));
    }
    for (; g < group_first.size(); ++g)
      before[g] = static_cast<std::int32_t>(row.size()) - 1;
    const std::uint32_t pad = row.empty() ? 0 : row.back();
    row.insert(row.end(), 4, pad);
  }
};

// x_i - x_j for pair k [m], across its periodic image if any: the one
// formula of the one-at-a-time test and of the gather, which works a
// contact's geometry out again and must find the test's numbers.
struct PairOffset {
  double dx, dy, dz;
  double rsq() const { return dx * dx + dy * dy + dz * dz; } // [m^2]
};
template <bool Periodic>
inline PairOffset pair_offset(const GrainPos& gi, const GrainPos& gj, const PairList& pl,
                              std::uint32_t k, double lx, double ly) {
  double dx = gi.x - gj.x, dy = gi.y - gj.y;
  if constexpr (Periodic) {
    dx += pl.shift_x[k] * lx;
    dy += pl.shift_y[k] * ly;
  }
  return {dx, dy, gi.z - gj.z};
}

// Pair k's contact just broke: it forgets its history (H numbers) and zeroes
// its buffer slot (B doubles), if it has one.
template <int B, int H>
inline void forget_contact(const RowTestOut& out, std::uint32_t k, std::uint32_t slot,
                           std::uint32_t in_group) {
  if (slot != in_group)
    for (int q = 0; q < B; ++q)
      out.buffer[std::size_t(slot) * B + q] = 0.0;
  // A contact breaks once in many steps: the branch is off the hot path.
  for (int q = 0; q < H; ++q)
    if (out.history)
      out.history[std::size_t(k) * H + q] = 0.0;
    else
      out.history_f[std::size_t(k) * H + q] = 0.0f;
}

// The pairs k + l of a chunk whose bit l is set in `broke` just broke;
// slot_of[l] is pair k + l's buffer slot (or in_group).
template <int B, int H>
inline void forget_contacts(const RowTestOut& out, std::uint32_t k, unsigned broke,
                            const std::uint32_t* slot_of, std::uint32_t in_group) {
  for (; broke; broke &= broke - 1) {
    const int l = __builtin_ctz(broke);
    forget_contact<B, H>(out, k + l, slot_of[l], in_group);
  }
}

// Row i's pairs [k_begin, k_end), one at a time; returns the new count.
template <bool Periodic, int B, int H>
inline int test_row_scalar(const RowTestIn& in, std::uint32_t i, std::uint32_t k_begin,
                           std::uint32_t k_end, std::uint32_t& cross, const RowTestOut& out,
                           int count) {
  std::uint8_t* __restrict touching = out.touching;
  const GrainPos& gi = in.pos[i];
  for (std::uint32_t k = k_begin; k < k_end; ++k) {
    const std::uint32_t j = in.pl->partner[k];
    const GrainPos& gj = in.pos[j];
    const double rsq = pair_offset<Periodic>(gi, gj, *in.pl, k, in.lx, in.ly).rsq();
    const double sum_r = gi.r + gj.r;
    const bool touches = rsq < sum_r * sum_r;
    const bool is_cross = j >= in.group_end;
    const std::uint32_t slot = is_cross ? cross : in.in_group;
    cross += is_cross;
    if (touching[k] && !touches) // rare: the contact just broke
      forget_contact<B, H>(out, k, slot, in.in_group);
    touching[k] = touches;
    out.entry[count] = k;
    out.lo[count] = i;
    out.slot[count] = slot;
    count += touches;
  }
  return count;
}

#ifdef HF_SIMD4
namespace row_test {

// For each 4-bit mask, the pshufb control that packs the 32-bit lanes set in
// it to the front, in order.
inline constexpr std::array<std::array<std::uint8_t, 16>, 16> kCompress = [] {
  std::array<std::array<std::uint8_t, 16>, 16> t{};
  for (int m = 0; m < 16; ++m) {
    int out = 0;
    for (int l = 0; l < 4; ++l)
      if (m >> l & 1) {
        for (int b = 0; b < 4; ++b)
          t[m][4 * out + b] = static_cast<std::uint8_t>(4 * l + b);
        ++out;
      }
    for (; out < 4; ++out)
      for (int b = 0; b < 4; ++b)
        t[m][4 * out + b] = 0x80; // zero
  }
  return t;
}();

// For each 4-bit mask, lane l holds the number of set bits below l (with:
// also bit l itself).
using LaneCounts = std::array<std::array<std::uint32_t, 4>, 16>;
constexpr LaneCounts bits_below(bool with) {
  LaneCounts t{};
  for (int m = 0; m < 16; ++m)
    for (int l = 0; l < 4; ++l)
      t[m][l] = static_cast<std::uint32_t>(__builtin_popcount(m & ((1 << (l + with)) - 1)));
  return t;
}
inline constexpr LaneCounts kPrefix = bits_below(false), kUpTo = bits_below(true);

} // namespace row_test

// The same, four pairs at a time, over a run of the list's pairs that may
// span rows (a row is about 4 pairs long, so a loop per row would leave lanes
// idle and mispredict its exit at most rows). Tests pairs [k, k_end) until the
// block has no room for four more; k, r and cross then say where it stopped.
// r is the position in rows.row of the row of pair k - 1.
// One function of about 90 lines, on purpose: the whole loop is one
// kernel whose vector state stays in registers from one chunk to the next.
template <bool Periodic, int B, int H>
inline int test_pairs_avx2(const RowTestIn& in, const PairRows& rows, std::uint32_t& k,
                           std::uint32_t k_end, std::int32_t& r, std::uint32_t& cross,
                           const RowTestOut& out, int count, int capacity) {
  const GrainPos* __restrict pos = in.pos;
  const PairList& pl = *in.pl;
  const double lx = in.lx, ly = in.ly;
  std::uint32_t* __restrict entry = out.entry;
  std::uint32_t* __restrict lo = out.lo;
  std::uint32_t* __restrict slot = out.slot;
  std::uint8_t* __restrict touching = out.touching;
  const std::uint8_t* first = rows.first.data();
  const std::uint32_t* row_of = rows.row.data();
  const __m128i last_in_group = _mm_set1_epi32(static_cast<int>(in.group_end) - 1);
  const __m128i none = _mm_set1_epi32(static_cast<int>(in.in_group));
  const std::uint32_t* partner = pl.partner.data();
  const std::uint32_t last = k_end - 1;
  for (; k < k_end && count + 4 <= capacity; k += 4) {
    const std::uint32_t k1 = std::min(k + 1, last), k2 = std::min(k + 2, last),
                        k3 = std::min(k + 3, last);
    const std::uint32_t j0 = partner[k], j1 = partner[k1], j2 = partner[k2], j3 = partner[k3];
    const unsigned valid = (1u << std::min<std::uint32_t>(4, k_end - k)) - 1;
    // Each lane's row: the rows begun up to it (bit k of `first`) counted on
    // from r; a lane past the run repeats the last one's.
    std::uint32_t bits;
    std::memcpy(&bits, first + (k >> 3), 4);
    const unsigned begun = (bits >> (k & 7)) & valid;
    const std::uint32_t* up_to = row_test::kUpTo[begun].data();
    const std::uint32_t i0 = row_of[r + up_to[0]], i1 = row_of[r + up_to[1]],
                        i2 = row_of[r + up_to[2]], i3 = row_of[r + up_to[3]];
    r += __builtin_popcount(begun);
    // pos = (x, y, z, r) for the four rows' grains and the four partners, transposed.
    __m256d xi = _mm256_load_pd(&pos[i0].x), yi = _mm256_load_pd(&pos[i1].x),
            zi = _mm256_load_pd(&pos[i2].x), ri = _mm256_load_pd(&pos[i3].x);
    simd4::transpose(xi, yi, zi, ri);
    __m256d xj = _mm256_load_pd(&pos[j0].x), yj = _mm256_load_pd(&pos[j1].x),
            zj = _mm256_load_pd(&pos[j2].x), rj = _mm256_load_pd(&pos[j3].x);
    simd4::transpose(xj, yj, zj, rj);
    __m256d dx = _mm256_sub_pd(xi, xj), dy = _mm256_sub_pd(yi, yj);
    if constexpr (Periodic) {
      // The four pairs' image shifts, read four bytes at once (the lists keep
      // kShiftPad bytes to spare); lanes past the run are not used.
      const auto shifts = [k](const std::vector<std::int8_t>& v) {
        std::int32_t four;
        std::memcpy(&four, v.data() + k, 4);
        return _mm256_cvtepi32_pd(_mm_cvtepi8_epi32(_mm_cvtsi32_si128(four)));
      };
      const __m256d shx = shifts(pl.shift_x), shy = shifts(pl.shift_y);
      dx = _mm256_add_pd(dx, _mm256_mul_pd(shx, _mm256_set1_pd(lx)));
      dy = _mm256_add_pd(dy, _mm256_mul_pd(shy, _mm256_set1_pd(ly)));
    }
    const __m256d dz = _mm256_sub_pd(zi, zj);
    const __m256d rsq = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                      _mm256_mul_pd(dz, dz));
    const __m256d sum_r = _mm256_add_pd(ri, rj);
    const unsigned touches = static_cast<unsigned>(_mm256_movemask_pd(
                                 _mm256_cmp_pd(rsq, _mm256_mul_pd(sum_r, sum_r), _CMP_LT_OQ))) &
                             valid;
    // Cross-group pairs (j >= group_end) take the next slots in list order.
    const __m128i js = _mm_setr_epi32(static_cast<int>(j0), static_cast<int>(j1),
                                      static_cast<int>(j2), static_cast<int>(j3));
    const __m128i is_cross = _mm_cmpgt_epi32(js, last_in_group);
    const unsigned cross_mask =
        static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(is_cross))) & valid;
    const __m128i prefix =
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(row_test::kPrefix[cross_mask].data()));
    const __m128i slots = _mm_blendv_epi8(
        none, _mm_add_epi32(_mm_set1_epi32(static_cast<int>(cross)), prefix), is_cross);
    cross += static_cast<std::uint32_t>(__builtin_popcount(cross_mask));
    // The touching flags of the four pairs (bytes past the run are kept).
    std::uint32_t flags;
    std::memcpy(&flags, touching + k, 4);
    const unsigned was = static_cast<unsigned>(_pext_u32(flags, 0x01010101u));
    const std::uint32_t valid_bytes = _pdep_u32(valid, 0x01010101u) * 0xffu;
    flags = (flags & ~valid_bytes) | _pdep_u32(touches, 0x01010101u);
    std::memcpy(touching + k, &flags, 4);
    if (unsigned broke = was & ~touches & valid) { // rare: contacts just broke
      alignas(16) std::uint32_t slot_of[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(slot_of), slots);
      forget_contacts<B, H>(out, k, broke, slot_of, in.in_group);
    }
    // The touching lanes, packed to the front, at `count`.
    const __m128i pack =
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(row_test::kCompress[touches].data()));
    const __m128i entries =
        _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)), _mm_setr_epi32(0, 1, 2, 3));
    const __m128i lanes_row = _mm_setr_epi32(static_cast<int>(i0), static_cast<int>(i1),
                                             static_cast<int>(i2), static_cast<int>(i3));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(entry + count), _mm_shuffle_epi8(entries, pack));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(slot + count), _mm_shuffle_epi8(slots, pack));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(lo + count), _mm_shuffle_epi8(lanes_row, pack));
    count += __builtin_popcount(touches);
  }
  return count;
}
#endif

} // namespace hf
