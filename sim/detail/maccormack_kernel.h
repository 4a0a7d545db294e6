// The MacCormack step loop, built twice: for the baseline ISA and for AVX2 (selected at run
// time). Both builds use the same IEEE operations element by element (no FMA contraction,
// no reductions), so they give bitwise identical results; only the vector width differs.
#pragma once

#include <vector>

#include "sim/detail/model.h"

namespace washboard::sim::detail {

// N cells at [1, N] with one ghost cell each side ([0] = cell N-1, [N+1] = cell 0), so both
// stencils run over one uniform loop with no index wrapping.
struct MacCormackArrays {
  int n = 0;
  double *H = nullptr, *Z = nullptr, *Y = nullptr;
  double *Hs = nullptr, *Zs = nullptr, *Ys = nullptr;  // predictor
  const double* shift = nullptr;                       // subtracted from H in mu's argument
};

// Owned arrays (with ghost cells) for one case at H = Z = H0, Y = 0, no softness shift:
// the state that the kernels' tests and benchmarks step.
struct MacCormackStorage {
  explicit MacCormackStorage(const std::vector<double>& H0)
      : n(static_cast<int>(H0.size())), v(7 * (H0.size() + 2), 0.0) {
    for (int j = 0; j < n; ++j) v[j + 1] = v[(n + 2) + j + 1] = H0[j];
  }
  MacCormackArrays arrays() {
    const std::size_t s = n + 2;
    return {n, &v[0], &v[s], &v[2 * s], &v[3 * s], &v[4 * s], &v[5 * s], &v[6 * s]};
  }
  int n;
  std::vector<double> v;
};

// Per-segment constants, hoisted so the loops see plain scalars.
struct MacCormackConstants {
  double dt = 0, r = 0, two_gamma = 0, two_gamma_r = 0;  // r = dt / dx
  Softness softness;
};

void maccormack_steps_baseline(const MacCormackArrays& a, const MacCormackConstants& k,
                               long long count);
void maccormack_steps_avx2(const MacCormackArrays& a, const MacCormackConstants& k,
                           long long count);

// Unilateral contact (docs/model.md §2.11): the same loops, with gravity alone where
// 1 + H - Z <= 0; where the tyre presses, the bilateral kernel's bits.
void maccormack_unilateral_steps_baseline(const MacCormackArrays& a, const MacCormackConstants& k,
                                          long long count);
void maccormack_unilateral_steps_avx2(const MacCormackArrays& a, const MacCormackConstants& k,
                                      long long count);

// The kernel for this CPU (AVX2 if it has it).
using MacCormackKernel = void (*)(const MacCormackArrays&, const MacCormackConstants&, long long);
MacCormackKernel maccormack_kernel();
MacCormackKernel maccormack_unilateral_kernel();

}  // namespace washboard::sim::detail
