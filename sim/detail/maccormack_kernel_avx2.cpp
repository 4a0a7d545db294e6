// Compiled with -mavx2 (sim/CMakeLists.txt) and called only after a CPU check.
#include "sim/detail/maccormack_batch.h"
#include "sim/detail/maccormack_kernel.h"

#include "sim/detail/maccormack_kernel.inc"

namespace washboard::sim::detail {

void maccormack_steps_avx2(const MacCormackArrays& a, const MacCormackConstants& k,
                           long long count) {
  steps<false>(a, k, count);
}

void maccormack_unilateral_steps_avx2(const MacCormackArrays& a, const MacCormackConstants& k,
                                      long long count) {
  steps<true>(a, k, count);
}

void maccormack_batch_steps_avx2(const MacCormackBatchArrays& a, const MacCormackBatchConstants& k,
                                 long long count) {
  batch_steps_any(a, k, count);
}

}  // namespace washboard::sim::detail
