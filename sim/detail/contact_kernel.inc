// Body of the contact-force loops (sim/detail/contact_kernel.h); included by
// contact_kernel_{baseline,avx2}.cpp.
// Internal linkage and no calls into the standard library: nothing compiled here for AVX2
// may end up shared with (and called from) baseline code.
namespace {

using washboard::sim::detail::Softness;

// restrict on parameters (GCC honours it there, not on locals) lets the loops vectorise.
[[gnu::always_inline]] inline void vehicle_rates(int n, const double* __restrict H,
                                                 const double* __restrict Z,
                                                 const double* __restrict shift, Softness s,
                                                 double* __restrict dH) {
  for (int j = 0; j < n; ++j) {
    const double F = 1.0 + H[j] - Z[j];
    dH[j] = -s.mu(H[j] - shift[j]) * (F > 0.0 ? F : 0.0);
  }
}

[[gnu::always_inline]] inline void class_rates(int n, const double* __restrict H,
                                               const double* __restrict Z,
                                               const double* __restrict shift, Softness s,
                                               double r2, double* __restrict dH) {
  for (int j = 0; j < n; ++j) {
    const double F = 1.0 + r2 * (H[j] - Z[j]);
    dH[j] -= s.mu(H[j] - shift[j]) * (F > 0.0 ? F : 0.0);
  }
}

}  // namespace
