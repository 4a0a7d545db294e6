// WASHBOARD_AVX2_CLONE: a function built twice, for the baseline ISA and for AVX2, the one
// the CPU can run chosen when the program loads (GCC's target_clones). For the quasi-static
// solver's loops over cells, whose operations are element by element: without FMA (AVX2
// only) the wider build performs the same IEEE operations in the same order, so both give
// the same bits (sim/CMakeLists.txt builds the contact and MacCormack kernels the same way,
// by hand). Only the marked function's own code and what is inlined into it is cloned; what
// it calls runs as built for the baseline.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define WASHBOARD_AVX2_CLONE [[gnu::target_clones("avx2", "default")]]
#else
#define WASHBOARD_AVX2_CLONE
#endif
