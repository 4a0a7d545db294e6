// Linear theory of the road model (docs/model.md §2.6): constant softness, an
// amplitude small enough that the tyre never leaves the road. The fundamental mode of H
// then grows or decays as exp(sigma t).
#pragma once

#include <vector>

#include "sim/parameters.h"
#include "sim/solver.h"

namespace washboard::sim {

// sigma = mu k^2 (1 - k^2) / ((1 - k^2)^2 + 4 Gamma^2 k^2) w0, in 1/s, for constant softness
// c [m/(Pa s)]; k = 2 pi v / (lambda w0), Gamma = b / (2 M w0), mu = c M w0 / S.
double linear_growth_rate_per_s(const Vehicle& vehicle, double c_m_per_Pa_s, double wavelength_m,
                                double damping_kg_s);

// The rate of a mixed traffic (docs/model.md §2.9): the linearised H_t is the
// share-weighted sum of the classes', so sigma = sum_i share_i sigma_i, each sigma_i the
// rate of class i alone (its vehicle, its damping) at constant softness c.
double linear_growth_rate_per_s(const std::vector<VehicleClass>& traffic, double c_m_per_Pa_s,
                                double wavelength_m);

// The wavelength the linear theory selects: lambda* = 2 pi v / (k* w0), k* the maximum of
// sigma over k, in (0, 1) for every damping (just below the resonance). Independent of the
// softness, which only scales sigma.
double fastest_growing_wavelength_m(const Vehicle& vehicle, double damping_kg_s);

// The growth rate of G(t) a run shows: the least-squares slope of ln G against t over the
// outputs at t >= from_s, in 1/s.
double measured_growth_rate_per_s(const CaseResult& result, double from_s);

// One run that measures a solver against sigma, the same for the report and the tests:
// constant softness with mu = 2e-3 (a few times the paper's, so that a short run shows the
// rate), h0 = 10 um (the tyre never leaves the road: the linear regime), 64 cells, 40
// outputs over a run in which ln G changes by 2, rtol 1e-9; the rate is fitted from the end
// of the first quarter on (after the start-up transient). `base` gives the method and the
// Courant number; `road` its softness argument.
struct LinearCheckRun {
  static constexpr double kMu = 2e-3;
  static constexpr double kInitialAmplitude_m = 1e-5;
  static constexpr int kCells = 64;
  Road road;
  SoftnessLaw law;  // constant: log10 c on both lines
  SolverOptions solver;
  Case c;
  double c_m_per_Pa_s = 0;
  double analytic_per_s = 0;  // sigma
  double fit_from_s = 0;      // measured_growth_rate_per_s(result, fit_from_s)
};
LinearCheckRun linear_check_run(const Vehicle& vehicle, const Road& road, const SolverOptions& base,
                                double wavelength_m, double damping_kg_s);

}  // namespace washboard::sim
