// Body of the MacCormack step loops, single-cell and batched (sim/detail/maccormack_batch.h);
// included by maccormack_kernel_{baseline,avx2}.cpp.
// Internal linkage and no calls into the standard library: nothing compiled here for AVX2
// may end up shared with (and called from) baseline code.
namespace {

using washboard::sim::detail::MacCormackArrays;
using washboard::sim::detail::MacCormackConstants;
using washboard::sim::detail::Softness;

inline double max0(double v) {
  return v > 0.0 ? v : 0.0;
}

// restrict on parameters (GCC honours it there, not on locals) lets both loops vectorise.
// Unilateral (docs/model.md §2.11): where 1 + H - Z <= 0 the spring and damper exert nothing
// and Y_t = -Y_x - 1 (gravity); where it is compressive, the bilateral expressions operation
// for operation, so that a run that never leaves the road gives the bilateral bits. The
// bilateral loops are instantiated without the select: their code is as it was.
template <bool Unilateral>
[[gnu::noinline]] void predictor(int n, const double* __restrict H, const double* __restrict Z,
                                 const double* __restrict Y, double* __restrict Hs,
                                 double* __restrict Zs, double* __restrict Ys,
                                 const double* __restrict sh, double dt, double r, double g2,
                                 double g2r, Softness s) {
  for (int j = 1; j <= n; ++j) {
    const double F = 1.0 + H[j] - Z[j];
    const double fH = -s.mu(H[j] - sh[j]) * max0(F);
    Hs[j] = H[j] + dt * fH;
    Zs[j] = Z[j] - r * (Z[j + 1] - Z[j]) + dt * Y[j];
    const double advected = Y[j] - r * (Y[j + 1] - Y[j]);
    const double held = advected + g2r * (H[j + 1] - H[j]) + dt * (g2 * (fH - Y[j]) - (Z[j] - H[j]));
    if constexpr (Unilateral) {
      Ys[j] = F > 0.0 ? held : advected - dt;
    } else {
      Ys[j] = held;
    }
  }
}

template <bool Unilateral>
[[gnu::noinline]] void corrector(int n, double* __restrict H, double* __restrict Z,
                                 double* __restrict Y, const double* __restrict Hs,
                                 const double* __restrict Zs, const double* __restrict Ys,
                                 const double* __restrict sh, double dt, double r, double g2,
                                 double g2r, Softness s) {
  for (int j = 1; j <= n; ++j) {
    const double F = 1.0 + Hs[j] - Zs[j];
    const double fH = -s.mu(Hs[j] - sh[j]) * max0(F);
    const double h = Hs[j] + dt * fH;
    const double z = Zs[j] - r * (Zs[j] - Zs[j - 1]) + dt * Ys[j];
    const double advected = Ys[j] - r * (Ys[j] - Ys[j - 1]);
    const double held =
        advected + g2r * (Hs[j] - Hs[j - 1]) + dt * (g2 * (fH - Ys[j]) - (Zs[j] - Hs[j]));
    double y = held;
    if constexpr (Unilateral) y = F > 0.0 ? held : advected - dt;
    H[j] = 0.5 * (H[j] + h);
    Z[j] = 0.5 * (Z[j] + z);
    Y[j] = 0.5 * (Y[j] + y);
  }
}

template <bool Unilateral>
void steps(const MacCormackArrays& a, const MacCormackConstants& k, long long count) {
  const int n = a.n;
  for (long long step = 0; step < count; ++step) {
    a.H[n + 1] = a.H[1];
    a.Z[n + 1] = a.Z[1];
    a.Y[n + 1] = a.Y[1];
    predictor<Unilateral>(n, a.H, a.Z, a.Y, a.Hs, a.Zs, a.Ys, a.shift, k.dt, k.r, k.two_gamma,
                          k.two_gamma_r, k.softness);
    a.Hs[0] = a.Hs[n];
    a.Zs[0] = a.Zs[n];
    a.Ys[0] = a.Ys[n];
    corrector<Unilateral>(n, a.H, a.Z, a.Y, a.Hs, a.Zs, a.Ys, a.shift, k.dt, k.r, k.two_gamma,
                          k.two_gamma_r, k.softness);
  }
}

}  // namespace

// The batched step (sim/detail/maccormack_batch.h): the loops above with j's body run for W cells
// side by side, the same expressions element for element. Only the cell loop vectorises,
// so W is a compile-time constant: no remainder, no runtime trip count.
namespace {

using washboard::sim::detail::MacCormackBatchArrays;
using washboard::sim::detail::MacCormackBatchConstants;

template <int W>
[[gnu::noinline]] void batch_predictor(int n, const double* __restrict H,
                                       const double* __restrict Z, const double* __restrict Y,
                                       double* __restrict Hs, double* __restrict Zs,
                                       double* __restrict Ys, const double* __restrict sh,
                                       double dt, double r, const double* __restrict g2,
                                       const double* __restrict g2r, Softness s) {
  for (int j = 1; j <= n; ++j) {
    const double shift = sh[j];
    const int o = j * W;
    for (int c = 0; c < W; ++c) {
      const int i = o + c;
      const double fH = -s.mu(H[i] - shift) * max0(1.0 + H[i] - Z[i]);
      Hs[i] = H[i] + dt * fH;
      Zs[i] = Z[i] - r * (Z[i + W] - Z[i]) + dt * Y[i];
      Ys[i] = Y[i] - r * (Y[i + W] - Y[i]) + g2r[c] * (H[i + W] - H[i]) +
              dt * (g2[c] * (fH - Y[i]) - (Z[i] - H[i]));
    }
  }
}

template <int W>
[[gnu::noinline]] void batch_corrector(int n, double* __restrict H, double* __restrict Z,
                                       double* __restrict Y, const double* __restrict Hs,
                                       const double* __restrict Zs, const double* __restrict Ys,
                                       const double* __restrict sh, double dt, double r,
                                       const double* __restrict g2, const double* __restrict g2r,
                                       Softness s) {
  for (int j = 1; j <= n; ++j) {
    const double shift = sh[j];
    const int o = j * W;
    for (int c = 0; c < W; ++c) {
      const int i = o + c;
      const double fH = -s.mu(Hs[i] - shift) * max0(1.0 + Hs[i] - Zs[i]);
      const double h = Hs[i] + dt * fH;
      const double z = Zs[i] - r * (Zs[i] - Zs[i - W]) + dt * Ys[i];
      const double y = Ys[i] - r * (Ys[i] - Ys[i - W]) + g2r[c] * (Hs[i] - Hs[i - W]) +
                       dt * (g2[c] * (fH - Ys[i]) - (Zs[i] - Hs[i]));
      H[i] = 0.5 * (H[i] + h);
      Z[i] = 0.5 * (Z[i] + z);
      Y[i] = 0.5 * (Y[i] + y);
    }
  }
}

template <int W>
void batch_steps(const MacCormackBatchArrays& a, const MacCormackBatchConstants& k,
                 long long count) {
  const int n = a.n;
  for (long long step = 0; step < count; ++step) {
    for (int c = 0; c < W; ++c) {
      a.H[(n + 1) * W + c] = a.H[W + c];
      a.Z[(n + 1) * W + c] = a.Z[W + c];
      a.Y[(n + 1) * W + c] = a.Y[W + c];
    }
    batch_predictor<W>(n, a.H, a.Z, a.Y, a.Hs, a.Zs, a.Ys, a.shift, k.dt, k.r, k.two_gamma,
                       k.two_gamma_r, k.softness);
    for (int c = 0; c < W; ++c) {
      a.Hs[c] = a.Hs[n * W + c];
      a.Zs[c] = a.Zs[n * W + c];
      a.Ys[c] = a.Ys[n * W + c];
    }
    batch_corrector<W>(n, a.H, a.Z, a.Y, a.Hs, a.Zs, a.Ys, a.shift, k.dt, k.r, k.two_gamma,
                       k.two_gamma_r, k.softness);
  }
}

void batch_steps_any(const MacCormackBatchArrays& a, const MacCormackBatchConstants& k,
                     long long count) {
  if (a.width == 4) {
    batch_steps<4>(a, k, count);
  } else {
    batch_steps<8>(a, k, count);
  }
}

}  // namespace
