#include "sim/cost.h"

#include <algorithm>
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
// The characteristics' step is dx itself (Courant 1, solver.courant not read).
double explicit_steps(const Vehicle& vehicle, const Road& road, const SolverOptions& solver,
                      const Case& c) {
  const double courant = solver.method == Method::kCharacteristics ? 1.0 : solver.courant;
  if (road.initial == RoadInitial::kSine) {
    // w0 cancels: T / dt = (duration w0) / (courant lambda w0 / (v cells)).
    return solver.duration_s * vehicle.speed_m_s * grid_cells(vehicle, solver, c.wavelength_m) /
           (courant * c.wavelength_m);
  }
  const RoadGrid grid = road_grid(vehicle, road, solver, c.wavelength_m);
  return solver.duration_s * vehicle.speed_m_s * grid.cells / (courant * grid.length_m);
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
    if (solver.method == Method::kCharacteristics) {
      e.cost_per_cell_update = vehicle.contact == Contact::kUnilateral
                                   ? kCharacteristicsUnilateralCellCost
                                   : kCharacteristicsCellCost;
    }
  }
  return e;
}

QuasiStaticWork quasi_static_work(const QuasiStaticStart& start, const SolverOptions& solver,
                                  std::size_t snapshots, std::size_t classes) {
  // Dormand-Prince 5(4)'s stability boundary on the negative real axis.
  constexpr double kStabilityBoundary = 3.3;
  QuasiStaticWork w;
  const double events = solver.outputs + static_cast<double>(snapshots);
  const bool taken_over = start.implicit_available || start.rosenbrock_available;
  const double stiff = taken_over || !(start.stiffness_per_s >= 0)
                           ? 0
                           : solver.duration_s * start.stiffness_per_s / kStabilityBoundary;
  // A flat road (nothing settles differently) has no transient to speak of.
  const double tau_s = start.settlement_rate_m_s > 0 && start.max_height_m > 0
                           ? start.max_height_m / start.settlement_rate_m_s
                           : HUGE_VAL;
  const double transient = kQuasiStaticStepsPerEFold * std::log1p(solver.duration_s / tau_s);
  // A NaN rate (the law overflowing at the road's heights) is a run without end.
  w.steps = std::isnan(start.stiffness_per_s) || std::isnan(tau_s) ? HUGE_VAL
                                                                   : events + transient + stiff;
  w.stiffness_bound = stiff > events + transient;
  w.cell_evaluations =
      6.0 * w.steps * start.cells * static_cast<double>(std::max<std::size_t>(1, classes));
  w.fft_work = w.cell_evaluations * std::log2(std::max(start.cells, 2));
  return w;
}

}  // namespace washboard::sim
