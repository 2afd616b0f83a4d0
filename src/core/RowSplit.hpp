#pragma once
// Which particles each OpenMP thread works on in the per-particle loops
// (integration, force reduction): the rows the contact pass gave that thread
// at its last step, so that a grain's data stays in one core's cache from pass
// to pass instead of crossing between cores every step (on this 2-core EPYC,
// a mismatch of 6 % of the rows made the integration 50 % slower).
// The split decides only who computes a particle, never a result.
#include "core/ParticleStore.hpp"

#include <cstddef>
#include <omp.h>
#include <utility>
#include <vector>

namespace hf {

struct RowSplit {
  std::vector<std::size_t> first; // thread t of the contact pass: [first[t], first[t+1])

  // Thread t's rows of n among nt threads: the contact pass's if it ran with
  // as many threads over as many rows, else equal shares.
  std::pair<std::size_t, std::size_t> rows(std::size_t n, std::size_t t, std::size_t nt) const {
    if (first.size() == nt + 1 && first.back() == n) return {first[t], first[t + 1]};
    return {n * t / nt, n * (t + 1) / nt};
  }
  // The threads a per-particle loop over n particles runs on.
  static int threads(std::size_t n) { return n >= kParallelMin ? omp_get_max_threads() : 1; }
};

} // namespace hf
