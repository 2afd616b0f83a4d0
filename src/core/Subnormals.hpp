#pragma once
// Subnormal numbers (below 2.2e-308) flushed to zero while the simulation
// steps: the x86 FTZ and DAZ bits of MXCSR.
//
// Why: in a pile at rest the relative angular velocities decay geometrically
// (the rolling torque's cap stops them a step at a time), and once they are
// near 1e-155 their squares are subnormal. x86 cores handle a subnormal
// operand in microcode, many times slower: the hard-case pile of 10,000 grains
// ran at 85 ns per particle-step with them and 65 without (bench_dense_pile).
// Nothing physical in a DEM state lives below 1e-300, and the mode is the same
// on every thread, so runs stay bit for bit reproducible.
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace hf {

// Sets flush-to-zero and denormals-are-zero on the calling thread.
inline void flush_subnormals_on_this_thread() {
#if defined(__SSE2__)
  _mm_setcsr(_mm_getcsr() | 0x8040u); // FTZ (bit 15) | DAZ (bit 6)
#endif
}

// Sets them on the calling thread and on every thread of the OpenMP pool,
// which the hot loops' parallel regions reuse (a thread the pool adds later
// inherits the mode of the thread that creates it). Left set: the analysis
// that runs between steps sees the same mode on every thread too.
void flush_subnormals();

} // namespace hf
