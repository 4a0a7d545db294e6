#include "sim/cost.h"

#include <cmath>

#include "sim/grid.h"

namespace washboard::sim {

namespace {

// Working arrays of `cells` doubles each solver keeps (maccormack: 7; heun-central about as
// many; quasi-static: H, 9 Runge-Kutta stages and buffers, which its Rosenbrock integrator
// takes over, the Jacobian's 2, the steady response's kernel and the FFT's 5): an upper bound.
constexpr double kWorkingArrays = 20;
// A value kept in the result, in the JSON document built from it and in the written text.
constexpr double kBytesPerOutputValue = 8 + 16 + 24;

double memory_estimate(const SolverOptions& solver, double n, std::size_t snapshots, bool spectra) {
  // Spectra: cells / 2 bins at each output, and the analysis' copies of one profile.
  const double bins = spectra ? 0.5 * n * (static_cast<double>(solver.outputs) + 1) + 8 * n : 0;
  const double series = 3.0 * (static_cast<double>(solver.outputs) + 1) + bins;
  const double profiles = 3.0 * n * static_cast<double>(snapshots);
  return 8 * kWorkingArrays * n + (series + profiles) * kBytesPerOutputValue;
}

// T / dt with dx the sine's one-wavelength cell (as the solver has it), else the road's.
double explicit_steps(const Vehicle& vehicle, const Road& road, const SolverOptions& solver,
                      const Case& c) {
  if (road.initial == RoadInitial::kSine) {
    // w0 cancels: T / dt = (duration w0) / (courant lambda w0 / (v cells)).
    return solver.duration_s * vehicle.speed_m_s * grid_cells(vehicle, solver, c.wavelength_m) /
           (solver.courant * c.wavelength_m);
  }
  const RoadGrid grid = road_grid(vehicle, road, solver, c.wavelength_m);
  return solver.duration_s * vehicle.speed_m_s * grid.cells / (solver.courant * grid.length_m);
}

}  // namespace

RunEstimate estimate_run(const Vehicle& vehicle, const Road& road, const SolverOptions& solver,
                         const Case& c) {
  RunEstimate e;
  const RoadGrid grid = road_grid(vehicle, road, solver, c.wavelength_m);
  e.cells = grid.cells;
  e.road_length_m = grid.length_m;
  const double cells = e.cells;
  e.memory_bytes = memory_estimate(solver, cells, c.snapshots_s.size(),
                                   road.initial != RoadInitial::kSine || road.length_m != 0);
  if (solver.method != Method::kQuasiStatic) {
    e.steps_known = true;
    // Steps are shortened to land on each output and snapshot time: at most one extra each.
    e.steps = std::ceil(explicit_steps(vehicle, road, solver, c)) + solver.outputs +
              static_cast<double>(c.snapshots_s.size());
    e.cell_updates = e.steps * cells;
  }
  return e;
}

}  // namespace washboard::sim
