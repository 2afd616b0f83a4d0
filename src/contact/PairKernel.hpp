#pragma once
// The pair pass's kernel policy: which instruction set this build's kernels
// use, in one place. ContactForcePass.hpp asks PairKernel and holds no
// preprocessor test of its own; a new instruction set is added here.
//
// Every width fills the blocks with the same contacts in the same order and
// does the same IEEE operations on each (contact/RowTest.hpp,
// RowTestAvx512.hpp), so results are the same bit for bit whichever kernel a
// build has; CI checks it on three scenes (scripts/test-arch).
#include "contact/PairGather.hpp"
#include "contact/PairScatter.hpp"
#include "contact/RowTest.hpp"
#include "contact/RowTestAvx512.hpp"

namespace hf {

struct PairKernel {
#if defined(HF_SIMD8)
  static constexpr int row_test_lanes = 8; // AVX-512
  static constexpr const char* name = "avx512";
#elif defined(HF_SIMD4)
  static constexpr int row_test_lanes = 4; // AVX2
  static constexpr const char* name = "avx2";
#else
  static constexpr int row_test_lanes = 1; // one pair at a time, any x86-64
  static constexpr const char* name = "scalar";
#endif
  // Whether the row test runs across rows, several pairs at a time.
  static constexpr bool wide = row_test_lanes > 1;
  // The four-wide gather and scatter serve the laws with a tangential role
  // and no rolling one.
  template <class Law>
  static constexpr bool four_wide = wide&& Law::has_tangential && !Law::has_rolling;

  // The wide row test (wide builds only): pairs k .. k_end of the group into
  // the block, returning the block's new count.
  template <bool Periodic, int B, int H>
  static int test_pairs(const RowTestIn& in, const PairRows& rows, std::uint32_t& k,
                        std::uint32_t k_end, std::int32_t& r, std::uint32_t& cross,
                        const RowTestOut& out, int count, int capacity) {
#if defined(HF_SIMD8)
    return test_pairs_avx512<Periodic, B, H>(in, rows, k, k_end, r, cross, out, count, capacity);
#elif defined(HF_SIMD4)
    return test_pairs_avx2<Periodic, B, H>(in, rows, k, k_end, r, cross, out, count, capacity);
#else
    static_assert(B < 0, "the scalar build tests row by row (test_row_scalar)");
    return 0;
#endif
  }

  // Contacts c .. c + 3 gathered into the block's lanes (four_wide laws).
  template <class Law, bool Periodic, class Hist>
  static void gather(const GrainPos* __restrict pos, const GrainMotion* __restrict motion,
                     const PairList& pl, double lx, double ly, int c,
                     const Hist* __restrict history, const PairLanes<Law>& lanes) {
#if defined(HF_SIMD4)
    gather_four<Law, Periodic>(pos, motion, pl, lx, ly, c, history, lanes);
#else
    static_assert(!four_wide<Law>, "no four-wide gather in this build");
    (void)pos, (void)motion, (void)pl, (void)lx, (void)ly, (void)c, (void)history, (void)lanes;
#endif
  }

  // Contacts c .. c + n - 1 (n <= 4) added to their grains (four_wide laws).
  template <class Law>
  static void scatter(const PairBlock<Law>& b, int c, int n, const ScatterTo<true>& to) {
#if defined(HF_SIMD4)
    scatter_four<Law>(b, c, n, to);
#else
    static_assert(!four_wide<Law>, "no four-wide scatter in this build");
    (void)b, (void)c, (void)n, (void)to;
#endif
  }
};

} // namespace hf
