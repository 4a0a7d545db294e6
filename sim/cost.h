// What a run will cost, known before it starts, so that one that would take absurd time or
// memory can be refused up front.
//
// The explicit schemes (maccormack, heun-central) take a fixed number of steps:
//   dimensionless L = lambda w0 / v, dx = L / cells, dt = courant dx, T = duration w0,
//   steps = T / dt = duration_s * speed_m_s * cells / (courant * wavelength_m),
// cells from the grid rule (sim/grid.h).
// The paper's default case (64 cells, 1 m, 10 m/s, courant 0.5, 3600 s) is 4.6e6 steps and
// 2.9e8 cell updates. The quasi-static solver's steps are adaptive and cannot be known in
// advance: for it only the memory is estimated.
#pragma once

#include "sim/parameters.h"

namespace washboard::sim {

struct RunEstimate {
  bool steps_known = false;  // false for quasi-static (adaptive)
  int cells = 0;             // over the whole road, by the grid rule (sim/grid.h road_cells)
  double road_length_m = 0;  // the road's length: a whole number of wavelengths
  double steps = 0;
  double cell_updates = 0;
  double memory_bytes = 0;  // peak, results included: an upper bound
};

RunEstimate estimate_run(const Vehicle& vehicle, const Road& road, const SolverOptions& solver,
                         const Case& c);

}  // namespace washboard::sim
