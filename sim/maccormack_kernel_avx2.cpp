// Compiled with -mavx2 (sim/CMakeLists.txt) and called only after a CPU check.
#include "sim/maccormack_kernel.h"

#include "sim/maccormack_kernel.inc"

namespace washboard::sim::detail {

void maccormack_steps_avx2(const MacCormackArrays& a, const MacCormackConstants& k,
                           long long count) {
  steps(a, k, count);
}

}  // namespace washboard::sim::detail
