// dH/dt of the quasi-static solver's contact force (sim/quasi_static.cpp), and its Jacobian's
// local parts: its hot loops, one exponential a cell, built for the baseline ISA and for AVX2
// (sim/CMakeLists.txt) and chosen at run time, as the MacCormack kernel is.
#pragma once

#include "sim/detail/model.h"

namespace washboard::sim::detail {

// One vehicle: dH_j = -mu(H_j - shift_j) max(0, 1 + H_j - Z_j).
using ContactRates = void (*)(int n, const double* H, const double* Z, const double* shift,
                              Softness s, double* dH);
// One class of a mixture, added: dH_j -= mu_c(H_j - shift_j) max(0, 1 + r2 (H_j - Z_j)).
using ContactClassRates = void (*)(int n, const double* H, const double* Z, const double* shift,
                                   Softness s, double r2, double* dH);

// The same, with the Jacobian's local parts (the Rosenbrock integrator's W): for one vehicle
// diag_j = -(mu' F+ + mu [F > 0] (1 - z0)) and coupling_j = mu [F > 0], z0 the steady
// response's kernel at lag 0; for a class they are added to diag (its coupling row written),
// with F = 1 + r2 (H - Z) and the coupling r2 mu [F > 0].
using ContactLinearised = void (*)(int n, const double* H, const double* Z, const double* shift,
                                   Softness s, double z0, double* dH, double* diag,
                                   double* coupling);
using ContactClassLinearised = void (*)(int n, const double* H, const double* Z,
                                        const double* shift, Softness s, double r2, double z0,
                                        double* dH, double* diag, double* coupling);

struct ContactKernels {
  ContactRates vehicle;
  ContactClassRates add_class;
  ContactLinearised vehicle_linearised;
  ContactClassLinearised add_class_linearised;
};

// The AVX2 build where the CPU has it, else the baseline one: the same IEEE operations (no
// FMA), so the same bits.
ContactKernels contact_kernels();

void contact_rates_baseline(int n, const double* H, const double* Z, const double* shift,
                            Softness s, double* dH);
void contact_class_rates_baseline(int n, const double* H, const double* Z, const double* shift,
                                  Softness s, double r2, double* dH);
void contact_linearised_baseline(int n, const double* H, const double* Z, const double* shift,
                                 Softness s, double z0, double* dH, double* diag, double* coupling);
void contact_class_linearised_baseline(int n, const double* H, const double* Z, const double* shift,
                                       Softness s, double r2, double z0, double* dH, double* diag,
                                       double* coupling);
void contact_rates_avx2(int n, const double* H, const double* Z, const double* shift, Softness s,
                        double* dH);
void contact_class_rates_avx2(int n, const double* H, const double* Z, const double* shift,
                              Softness s, double r2, double* dH);

void contact_linearised_avx2(int n, const double* H, const double* Z, const double* shift,
                             Softness s, double z0, double* dH, double* diag, double* coupling);
void contact_class_linearised_avx2(int n, const double* H, const double* Z, const double* shift,
                                   Softness s, double r2, double z0, double* dH, double* diag,
                                   double* coupling);

}  // namespace washboard::sim::detail
