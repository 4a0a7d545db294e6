#include "sim/detail/maccormack_batch.h"
#include "sim/detail/maccormack_kernel.h"

#include "sim/detail/maccormack_kernel.inc"

namespace washboard::sim::detail {

void maccormack_steps_baseline(const MacCormackArrays& a, const MacCormackConstants& k,
                               long long count) {
  steps<false>(a, k, count);
}

void maccormack_unilateral_steps_baseline(const MacCormackArrays& a, const MacCormackConstants& k,
                                          long long count) {
  steps<true>(a, k, count);
}

void maccormack_batch_steps_baseline(const MacCormackBatchArrays& a,
                                     const MacCormackBatchConstants& k, long long count) {
  batch_steps_any(a, k, count);
}

MacCormackKernel maccormack_kernel() {
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx2")) return &maccormack_steps_avx2;
#endif
  return &maccormack_steps_baseline;
}

MacCormackKernel maccormack_unilateral_kernel() {
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx2")) return &maccormack_unilateral_steps_avx2;
#endif
  return &maccormack_unilateral_steps_baseline;
}

MacCormackBatchKernel maccormack_batch_kernel() {
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx2")) return &maccormack_batch_steps_avx2;
#endif
  return &maccormack_batch_steps_baseline;
}

}  // namespace washboard::sim::detail
