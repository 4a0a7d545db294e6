// Compiled with -mavx2 (sim/CMakeLists.txt) and called only after a CPU check.
#include "sim/detail/contact_kernel.h"

#include "sim/detail/contact_kernel.inc"

namespace washboard::sim::detail {

void contact_rates_avx2(int n, const double* __restrict H, const double* __restrict Z,
                        const double* __restrict shift, Softness s, double* __restrict dH) {
  vehicle_rates(n, H, Z, shift, s, dH);
}

void contact_class_rates_avx2(int n, const double* __restrict H, const double* __restrict Z,
                              const double* __restrict shift, Softness s, double r2,
                              double* __restrict dH) {
  class_rates(n, H, Z, shift, s, r2, dH);
}

}  // namespace washboard::sim::detail
