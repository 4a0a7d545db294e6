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

// dH/dt and the Jacobian's local parts (Rates::linearised, sim/quasi_static.cpp): the
// softness terms' diagonal and each cell's contact coupling, mu where the tyre presses.
[[gnu::always_inline]] inline void vehicle_linearised(int n, const double* __restrict H,
                                                      const double* __restrict Z,
                                                      const double* __restrict shift, Softness s,
                                                      double z0, double* __restrict dH,
                                                      double* __restrict diag,
                                                      double* __restrict coupling) {
  for (int j = 0; j < n; ++j) {
    const double a = H[j] - shift[j];
    const double F = 1.0 + H[j] - Z[j];
    const double mu = s.mu(a);
    const double pressed = F > 0.0 ? F : 0.0;
    const double slope = a > s.a_cross ? s.slope_a : s.slope_b;
    const double touching = F > 0.0 ? mu : 0.0;
    dH[j] = -mu * pressed;
    coupling[j] = touching;
    diag[j] = -(slope * mu * pressed + touching * (1.0 - z0));
  }
}

[[gnu::always_inline]] inline void class_linearised(int n, const double* __restrict H,
                                                    const double* __restrict Z,
                                                    const double* __restrict shift, Softness s,
                                                    double r2, double z0, double* __restrict dH,
                                                    double* __restrict diag,
                                                    double* __restrict coupling) {
  for (int j = 0; j < n; ++j) {
    const double a = H[j] - shift[j];
    const double F = 1.0 + r2 * (H[j] - Z[j]);
    const double mu = s.mu(a);
    const double pressed = F > 0.0 ? F : 0.0;
    const double slope = a > s.a_cross ? s.slope_a : s.slope_b;
    const double touching = F > 0.0 ? mu * r2 : 0.0;
    dH[j] -= mu * pressed;
    coupling[j] = touching;
    diag[j] -= slope * mu * pressed + touching * (1.0 - z0);
  }
}

}  // namespace
