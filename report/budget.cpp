#include "report/budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace washboard::report {

namespace {

std::string sci(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

std::string bytes(double v) {
  char buffer[32];
  if (v >= 1e9) {
    std::snprintf(buffer, sizeof buffer, "%.3g GB", v / 1e9);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.3g MB", v / 1e6);
  }
  return buffer;
}

// Not sim::to_string: the configuration fuzzer links this file without the solvers.
const char* method_name(sim::Method method) {
  switch (method) {
    case sim::Method::kMacCormack:
      return "maccormack";
    case sim::Method::kHeunCentral:
      return "heun-central";
    case sim::Method::kQuasiStatic:
      return "quasi-static";
  }
  return "?";
}

bool explicit_scheme(sim::Method method) {
  return method != sim::Method::kQuasiStatic;
}

// Working arrays of `cells` doubles each solver keeps (maccormack: 7; heun-central about as
// many; quasi-static: 11 Runge-Kutta stages and buffers plus the FFT's): an upper bound.
constexpr double kWorkingArrays = 16;
// A value kept in the result, in the JSON document built from it and in the written text.
constexpr double kBytesPerOutputValue = 8 + 16 + 24;

double memory_estimate(const sim::SolverOptions& solver, std::size_t snapshots) {
  const double n = solver.cells;
  const double series = 3.0 * (static_cast<double>(solver.outputs) + 1);
  const double profiles = 3.0 * n * static_cast<double>(snapshots);
  return 8 * kWorkingArrays * n + (series + profiles) * kBytesPerOutputValue;
}

// One line: what would be run, the estimate, the limit it breaks, and what to change.
[[noreturn]] void refuse(const std::string& what, const std::string& estimate,
                         const std::string& limit, const std::string& advice) {
  throw ConfigError(what + " would take an estimated " + estimate + " (limit " + limit +
                    "): refused before starting; " + advice);
}

void check_run(const std::string& what, const sim::SolverOptions& solver, const RunEstimate& e,
               const BudgetLimits& limits) {
  if (solver.cells > limits.max_cells) {
    refuse(what,
           sci(solver.cells) + " grid cells" +
               (e.steps_known ? " x " + sci(e.steps) + " steps" : std::string()) + " and " +
               bytes(e.memory_bytes),
           sci(limits.max_cells) + " cells", "lower solver.cells");
  }
  if (solver.outputs > limits.max_outputs) {
    refuse(what, sci(solver.outputs) + " output samples", sci(limits.max_outputs),
           "lower solver.outputs");
  }
  if (e.steps_known && !(e.steps <= limits.max_steps)) {
    refuse(what, sci(e.steps) + " steps (" + sci(e.cell_updates) + " cell updates)",
           sci(limits.max_steps) + " steps",
           "lower solver.duration_s or solver.cells, raise solver.courant, or use "
           "solver.method = \"quasi-static\"");
  }
  if (e.steps_known && !(e.cell_updates <= limits.max_cell_updates)) {
    refuse(what, sci(e.cell_updates) + " cell updates (" + sci(e.steps) + " steps)",
           sci(limits.max_cell_updates) + " cell updates",
           "lower solver.duration_s or solver.cells");
  }
  if (!(solver.duration_s <= limits.max_duration_s)) {
    refuse(what, sci(solver.duration_s) + " s of road time", sci(limits.max_duration_s) + " s",
           "lower solver.duration_s");
  }
  if (!(e.memory_bytes <= limits.max_memory_bytes)) {
    refuse(what, bytes(e.memory_bytes) + " of memory", bytes(limits.max_memory_bytes),
           "lower solver.cells, solver.outputs or the number of snapshots");
  }
}

}  // namespace

sim::RunControl run_control(const std::atomic<bool>* stop, const BudgetLimits& limits) {
  sim::RunControl control;
  control.stop = stop;
  control.max_steps = limits.max_steps;
  control.max_cell_updates = limits.max_cell_updates;
  control.max_cell_evaluations = limits.max_cell_evaluations;
  return control;
}

RunEstimate estimate_run(const sim::Vehicle& vehicle, const sim::SolverOptions& solver,
                         const sim::Case& c) {
  RunEstimate e;
  e.memory_bytes = memory_estimate(solver, c.snapshots_s.size());
  if (explicit_scheme(solver.method)) {
    e.steps_known = true;
    // w0 cancels: T / dt = (duration w0) / (courant lambda w0 / (v cells)).
    // Steps are shortened to land on each output and snapshot time: at most one extra each.
    e.steps = std::ceil(solver.duration_s * vehicle.speed_m_s * solver.cells /
                        (solver.courant * c.wavelength_m)) +
              solver.outputs + static_cast<double>(c.snapshots_s.size());
    e.cell_updates = e.steps * solver.cells;
  }
  return e;
}

void check_sim_budget(const Config& config, const std::vector<std::string>& case_names,
                      const BudgetLimits& limits) {
  for (const sim::Case& c : config.cases) {
    if (!case_names.empty() &&
        std::find(case_names.begin(), case_names.end(), c.name) == case_names.end()) {
      continue;
    }
    const RunEstimate e = estimate_run(config.vehicle, config.solver, c);
    check_run("case \"" + c.name + "\" (" + method_name(config.solver.method) + ")", config.solver,
              e, limits);
  }
}

void check_sweep_budget(const Config& config, const BudgetLimits& limits) {
  if (config.sweep.axes.empty()) return;
  sim::SolverOptions solver = config.solver;
  solver.method = config.sweep.method;
  const std::string what = std::string("the sweep (") + method_name(solver.method) + ")";

  double grid = 1;
  for (const SweepAxis& axis : config.sweep.axes) grid *= static_cast<double>(axis.values.size());
  if (!(grid <= limits.max_sweep_cells)) {
    refuse(what, sci(grid) + " grid points", sci(limits.max_sweep_cells) + " grid points",
           "lower the sweep counts");
  }

  // Steps depend on speed / wavelength only; over a product grid their sum factorises into
  // per-axis sums, so the estimate costs nothing even for a large grid.
  sim::Vehicle vehicle = config.vehicle;
  sim::Case c;
  c.wavelength_m = config.cases.empty() ? 1.0 : config.cases.front().wavelength_m;
  double others = 1, sum_speed = vehicle.speed_m_s, sum_inverse_wavelength = 1 / c.wavelength_m;
  for (const SweepAxis& axis : config.sweep.axes) {
    if (axis.parameter == "speed_m_s") {
      sum_speed = 0;
      for (double v : axis.values) sum_speed += v;
      vehicle.speed_m_s = *std::max_element(axis.values.begin(), axis.values.end());
    } else if (axis.parameter == "wavelength_m") {
      sum_inverse_wavelength = 0;
      for (double v : axis.values) sum_inverse_wavelength += 1 / v;
      c.wavelength_m = *std::min_element(axis.values.begin(), axis.values.end());
    } else {
      others *= static_cast<double>(axis.values.size());
    }
  }
  // The slowest grid point alone must be within a single run's limits.
  const RunEstimate worst = estimate_run(vehicle, solver, c);
  check_run(what + " at its slowest point", solver, worst, limits);

  if (worst.steps_known) {
    const double steps = others * std::ceil(solver.duration_s * sum_speed * sum_inverse_wavelength *
                                            solver.cells / solver.courant);
    const double updates = steps * solver.cells;
    if (!(updates <= limits.max_sweep_cell_updates)) {
      refuse(what, sci(updates) + " cell updates over " + sci(grid) + " grid points",
             sci(limits.max_sweep_cell_updates) + " cell updates",
             "lower the sweep counts, solver.duration_s or solver.cells, or use "
             "sweep.method = \"quasi-static\"");
    }
  }
}

}  // namespace washboard::report
