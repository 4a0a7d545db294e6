// Linear theory of the road model (docs/model.md §2.6): constant softness, an
// amplitude small enough that the tyre never leaves the road. The fundamental mode of H
// then grows or decays as exp(sigma t).
#pragma once

#include "sim/parameters.h"
#include "sim/solver.h"

namespace washboard::sim {

// sigma = mu k^2 (1 - k^2) / ((1 - k^2)^2 + 4 Gamma^2 k^2) w0, in 1/s, for constant softness
// c [m/(Pa s)]; k = 2 pi v / (lambda w0), Gamma = b / (2 M w0), mu = c M w0 / S.
double linear_growth_rate_per_s(const Vehicle& vehicle, double c_m_per_Pa_s, double wavelength_m,
                                double damping_kg_s);

// The growth rate of G(t) a run shows: the least-squares slope of ln G against t over the
// outputs at t >= from_s, in 1/s.
double measured_growth_rate_per_s(const CaseResult& result, double from_s);

}  // namespace washboard::sim
