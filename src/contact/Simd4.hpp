#pragma once
// The four-wide (AVX2) pieces the pair pass shares: whether the build has
// them, and the 4 x 4 transpose that turns four grains' or contacts' records
// into lanes and back (contact/RowTest.hpp, PairGather.hpp, PairScatter.hpp).
#if defined(__AVX2__) && defined(__BMI2__)
#include <immintrin.h>
#define HF_SIMD4 1

namespace hf::simd4 {

// Rows a, b, c, d of a 4 x 4 matrix of doubles become its columns.
inline void transpose(__m256d& a, __m256d& b, __m256d& c, __m256d& d) {
  const __m256d t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b),
                t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
  a = _mm256_permute2f128_pd(t0, t2, 0x20);
  b = _mm256_permute2f128_pd(t1, t3, 0x20);
  c = _mm256_permute2f128_pd(t0, t2, 0x31);
  d = _mm256_permute2f128_pd(t1, t3, 0x31);
}

} // namespace hf::simd4
#endif
