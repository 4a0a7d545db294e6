// dH/dt of the quasi-static solver's contact force (sim/quasi_static.cpp): its hot loop, one
// exponential a cell, built for the baseline ISA and for AVX2 (sim/CMakeLists.txt) and chosen
// at run time, as the MacCormack kernel is.
#pragma once

#include "sim/detail/model.h"

namespace washboard::sim::detail {

// One vehicle: dH_j = -mu(H_j - shift_j) max(0, 1 + H_j - Z_j).
using ContactRates = void (*)(int n, const double* H, const double* Z, const double* shift,
                              Softness s, double* dH);
// One class of a mixture, added: dH_j -= mu_c(H_j - shift_j) max(0, 1 + r2 (H_j - Z_j)).
using ContactClassRates = void (*)(int n, const double* H, const double* Z, const double* shift,
                                   Softness s, double r2, double* dH);

struct ContactKernels {
  ContactRates vehicle;
  ContactClassRates add_class;
};

// The AVX2 build where the CPU has it, else the baseline one: the same IEEE operations (no
// FMA), so the same bits.
ContactKernels contact_kernels();

void contact_rates_baseline(int n, const double* H, const double* Z, const double* shift,
                            Softness s, double* dH);
void contact_class_rates_baseline(int n, const double* H, const double* Z, const double* shift,
                                  Softness s, double r2, double* dH);
void contact_rates_avx2(int n, const double* H, const double* Z, const double* shift, Softness s,
                        double* dH);
void contact_class_rates_avx2(int n, const double* H, const double* Z, const double* shift,
                              Softness s, double r2, double* dH);

}  // namespace washboard::sim::detail
