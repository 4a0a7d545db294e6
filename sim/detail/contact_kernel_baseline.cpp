#include "sim/detail/contact_kernel.h"

#include "sim/detail/contact_kernel.inc"

namespace washboard::sim::detail {

void contact_rates_baseline(int n, const double* __restrict H, const double* __restrict Z,
                            const double* __restrict shift, Softness s, double* __restrict dH) {
  vehicle_rates(n, H, Z, shift, s, dH);
}

void contact_class_rates_baseline(int n, const double* __restrict H, const double* __restrict Z,
                                  const double* __restrict shift, Softness s, double r2,
                                  double* __restrict dH) {
  class_rates(n, H, Z, shift, s, r2, dH);
}

void contact_linearised_baseline(int n, const double* __restrict H, const double* __restrict Z,
                                 const double* __restrict shift, Softness s, double z0,
                                 double* __restrict dH, double* __restrict diag,
                                 double* __restrict coupling) {
  vehicle_linearised(n, H, Z, shift, s, z0, dH, diag, coupling);
}

void contact_class_linearised_baseline(int n, const double* __restrict H,
                                       const double* __restrict Z, const double* __restrict shift,
                                       Softness s, double r2, double z0, double* __restrict dH,
                                       double* __restrict diag, double* __restrict coupling) {
  class_linearised(n, H, Z, shift, s, r2, z0, dH, diag, coupling);
}

ContactKernels contact_kernels() {
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx2")) {
    return {&contact_rates_avx2, &contact_class_rates_avx2, &contact_linearised_avx2,
            &contact_class_linearised_avx2};
  }
#endif
  return {&contact_rates_baseline, &contact_class_rates_baseline, &contact_linearised_baseline,
          &contact_class_linearised_baseline};
}

}  // namespace washboard::sim::detail
