#include "core/Subnormals.hpp"

#include <omp.h>

namespace hf {

void flush_subnormals() {
  flush_subnormals_on_this_thread();
#pragma omp parallel num_threads(omp_get_max_threads())
  flush_subnormals_on_this_thread();
}

} // namespace hf
