// The dense LU of the quasi-static Rosenbrock integrator's stiff block (sim/quasi_static.cpp):
// row-major m x m, partial pivoting, about 30 rows on the paper's grid. Built for the baseline
// ISA and for AVX2 (GCC's target_clones, chosen when the program loads); AVX2 without FMA
// performs the same IEEE operations in the same order, so both give the same bits.
#pragma once

namespace washboard::sim::detail {

// In place: a becomes L (unit diagonal, below) and U (above), with U's diagonal stored as
// its reciprocal, for lu_solve; the row swaps go to piv, applied to whole rows as LAPACK's
// getrf does. A zero pivot is not an error here: it gives infinities,
// and the integrator's NaN error estimate then rejects the step.
void lu_factor(double* a, int m, int* piv);

// b becomes the solution of A x = b, with a and piv from lu_factor.
void lu_solve(const double* a, int m, const int* piv, double* b);

}  // namespace washboard::sim::detail
