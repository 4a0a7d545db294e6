// Body of the contact-force loops (sim/detail/contact_kernel.h); included by
// contact_kernel_{baseline,avx2}.cpp.
// Internal linkage and no calls into the standard library: nothing compiled here for AVX2
// may end up shared with (and called from) baseline code.
namespace {

using washboard::sim::detail::Softness;

// The rates loops go over the road in blocks of kBlock cells and skip the softness rate's
// exponential in a block where no cell is touching (F <= 0 throughout): there mu max(0, F)
// is 0 whatever mu, which fast_exp keeps finite. Out of contact lies a contiguous stretch of
// about 40 % of the road on the paper's cases (the tyre leaves the ground behind each
// crest), so whole blocks fall in it: 25.1 % -> 22.6 % of the paper's 1 h quasi-static run.
// The bits are those of the plain loop: a NaN F counts as touching, so that a NaN height still
// makes dH NaN and its step is rejected.
constexpr int kBlock = 8;

// restrict on parameters (GCC honours it there, not on locals) lets the loops vectorise.
[[gnu::always_inline]] inline void vehicle_rates(int n, const double* __restrict H,
                                                 const double* __restrict Z,
                                                 const double* __restrict shift, Softness s,
                                                 double* __restrict dH) {
  int j = 0;
  for (; j + kBlock <= n; j += kBlock) {
    bool touching = false;
    for (int q = j; q < j + kBlock; ++q) touching |= !(1.0 + H[q] - Z[q] <= 0.0);
    if (!touching) {
      for (int q = j; q < j + kBlock; ++q) dH[q] = -0.0;  // -(mu * 0)
      continue;
    }
    for (int q = j; q < j + kBlock; ++q) {
      const double F = 1.0 + H[q] - Z[q];
      dH[q] = -s.mu(H[q] - shift[q]) * (F > 0.0 ? F : 0.0);
    }
  }
  for (; j < n; ++j) {
    const double F = 1.0 + H[j] - Z[j];
    dH[j] = -s.mu(H[j] - shift[j]) * (F > 0.0 ? F : 0.0);
  }
}

[[gnu::always_inline]] inline void class_rates(int n, const double* __restrict H,
                                               const double* __restrict Z,
                                               const double* __restrict shift, Softness s,
                                               double r2, double* __restrict dH) {
  int j = 0;
  for (; j + kBlock <= n; j += kBlock) {
    bool touching = false;
    for (int q = j; q < j + kBlock; ++q) touching |= !(1.0 + r2 * (H[q] - Z[q]) <= 0.0);
    if (!touching) continue;  // dH - mu * 0 is dH
    for (int q = j; q < j + kBlock; ++q) {
      const double F = 1.0 + r2 * (H[q] - Z[q]);
      dH[q] -= s.mu(H[q] - shift[q]) * (F > 0.0 ? F : 0.0);
    }
  }
  for (; j < n; ++j) {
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
