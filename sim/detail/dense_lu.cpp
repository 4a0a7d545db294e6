#include "sim/detail/dense_lu.h"

#include <algorithm>
#include <cmath>

#include "sim/detail/avx2_clone.h"

namespace washboard::sim::detail {

namespace {

// sum_{q in [begin, end)} row[q] x[q] in four interleaved partial sums: one running sum made
// each triangular solve a chain of m^2 / 2 dependent additions. (A column-major LU, whose
// solves are updates down contiguous columns instead, was slower: 1.40 ms against 1.19 ms
// on the paper's 1 h case.)
[[gnu::always_inline]] inline double dot(const double* __restrict row, const double* __restrict x,
                                         int begin, int end) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int q = begin;
  for (; q + 4 <= end; q += 4) {
    s0 += row[q] * x[q];
    s1 += row[q + 1] * x[q + 1];
    s2 += row[q + 2] * x[q + 2];
    s3 += row[q + 3] * x[q + 3];
  }
  for (; q < end; ++q) s0 += row[q] * x[q];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

WASHBOARD_AVX2_CLONE void lu_factor(double* a, int m, int* piv) {
  for (int k = 0; k < m; ++k) {
    int p = k;
    double largest = std::fabs(a[k * m + k]);
    for (int i = k + 1; i < m; ++i) {
      if (std::fabs(a[i * m + k]) > largest) {
        largest = std::fabs(a[i * m + k]);
        p = i;
      }
    }
    piv[k] = p;
    if (p != k) std::swap_ranges(a + k * m, a + k * m + m, a + p * m);
    const double inverse = 1.0 / a[k * m + k];
    const double* __restrict pivot_row = a + k * m;
    for (int i = k + 1; i < m; ++i) {
      double* __restrict row = a + i * m;
      const double l = row[k] *= inverse;
      for (int q = k + 1; q < m; ++q) row[q] -= l * pivot_row[q];
    }
    a[k * m + k] = inverse;  // the solves multiply by it (dense_lu.h)
  }
}

// Each row's terms in the unknowns found before the last come first, the last one's after:
// only that term, a multiplication by U's reciprocal diagonal and two subtractions wait for
// the row before, so the processor overlaps the rows' dot products. (Dot products that ended
// on it, and a division, made the solves a chain of the rows' whole latencies.)
WASHBOARD_AVX2_CLONE void lu_solve(const double* a, int m, const int* piv, double* b) {
  if (m == 0) return;
  for (int k = 0; k < m; ++k) std::swap(b[k], b[piv[k]]);
  for (int i = 1; i < m; ++i) {
    const double* row = a + i * m;
    b[i] = (b[i] - dot(row, b, 0, i - 1)) - row[i - 1] * b[i - 1];
  }
  b[m - 1] *= a[(m - 1) * m + m - 1];
  for (int i = m - 2; i >= 0; --i) {
    const double* row = a + i * m;
    b[i] = ((b[i] - dot(row, b, i + 2, m)) - row[i + 1] * b[i + 1]) * row[i];
  }
}

}  // namespace washboard::sim::detail
