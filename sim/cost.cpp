#include "sim/cost.h"

#include <cmath>

#include "sim/grid.h"

namespace washboard::sim {

namespace {

// Working arrays of `cells` doubles each solver keeps (maccormack: 7; heun-central about as
// many; quasi-static: 11 Runge-Kutta stages and buffers plus the FFT's): an upper bound.
constexpr double kWorkingArrays = 16;
// A value kept in the result, in the JSON document built from it and in the written text.
constexpr double kBytesPerOutputValue = 8 + 16 + 24;

double memory_estimate(const SolverOptions& solver, double n, std::size_t snapshots) {
  const double series = 3.0 * (static_cast<double>(solver.outputs) + 1);
  const double profiles = 3.0 * n * static_cast<double>(snapshots);
  return 8 * kWorkingArrays * n + (series + profiles) * kBytesPerOutputValue;
}

}  // namespace

RunEstimate estimate_run(const Vehicle& vehicle, const Road& road, const SolverOptions& solver,
                         const Case& c) {
  RunEstimate e;
  e.cells = road_cells(vehicle, road, solver, c.wavelength_m);
  e.road_length_m = road_wavelengths(road, c.wavelength_m) * c.wavelength_m;
  const double cells = e.cells;
  // The cell size, and so the step, is the one-wavelength grid's on a road of any length.
  const double cells_per_wavelength = grid_cells(vehicle, solver, c.wavelength_m);
  e.memory_bytes = memory_estimate(solver, cells, c.snapshots_s.size());
  if (solver.method != Method::kQuasiStatic) {
    e.steps_known = true;
    // w0 cancels: T / dt = (duration w0) / (courant lambda w0 / (v cells)).
    // Steps are shortened to land on each output and snapshot time: at most one extra each.
    e.steps = std::ceil(solver.duration_s * vehicle.speed_m_s * cells_per_wavelength /
                        (solver.courant * c.wavelength_m)) +
              solver.outputs + static_cast<double>(c.snapshots_s.size());
    e.cell_updates = e.steps * cells;
  }
  return e;
}

}  // namespace washboard::sim
