// Up-front cost estimates: a run that would take absurd time or memory is refused before it
// starts, with the estimate in the message, instead of running for days or being killed by
// the kernel's OOM killer halfway through a night.
//
// The explicit schemes (maccormack, heun-central) take a fixed number of steps:
//   dimensionless L = lambda w0 / v, dx = L / cells, dt = courant dx, T = duration w0,
//   steps = T / dt = duration_s * speed_m_s * cells / (courant * wavelength_m).
// The paper's default case (64 cells, 1 m, 10 m/s, courant 0.5, 3600 s) is 4.6e6 steps and
// 2.9e8 cell updates. The quasi-static solver's steps are adaptive and cannot be known in
// advance: for it the grid, the outputs, the road time and the memory are bounded up front,
// and its work while it runs (run_control: attempted steps, cell evaluations of dH/dt).
#pragma once

#include <atomic>
#include <string>

#include "app/config.h"
#include "sim/solver.h"

namespace washboard::app {

// The limits, chosen so that the paper's defaults pass by a wide margin (factor in brackets)
// while 10^7 cells or 10^9 steps are refused.
struct BudgetLimits {
  double max_cells = 1 << 20;                 // grid cells per run [16384x the default 64]
  double max_outputs = 1e6;                   // solver.outputs [16667x the default 60]
  double max_steps = 2e8;                     // explicit steps per run [43x]
  double max_cell_updates = 1e11;             // explicit cells x steps per run [339x]
  double max_memory_bytes = 4.0 * (1 << 30);  // estimated peak per run, results included
  double max_sweep_cells = 1e6;               // grid points of a sweep [977x the 32x32 default]
  double max_sweep_cell_updates = 1e13;       // explicit, summed over a sweep
  double max_duration_s = 1e7;                // road time per run, every method [2778x]
  // Quasi-static, while it runs: cells x evaluations of dH/dt. One costs about 20 ns (64
  // cells), so this is minutes of work, as max_cell_updates is for the explicit schemes; the
  // paper's cases take 9e4 [2e5x], at the largest grid (2^20 cells) about 6e9. A stiff law
  // is stopped long before, when its step size collapses (sim/quasi_static.cpp).
  double max_cell_evaluations = 2e10;
};

// The limits a solver itself keeps to (sim::RunControl), with `stop` as its stop request:
// for runs the configuration does not describe whole (the report's checks, fitted laws) and
// for the quasi-static solver, whose work is known only as it goes.
sim::RunControl run_control(const std::atomic<bool>* stop, const BudgetLimits& limits = {});

struct RunEstimate {
  bool steps_known = false;  // false for quasi-static (adaptive)
  double steps = 0;
  double cell_updates = 0;
  double memory_bytes = 0;
};

RunEstimate estimate_run(const sim::Vehicle& vehicle, const sim::SolverOptions& solver,
                         const sim::Case& c);

// The largest Courant number at which MacCormack is stable on this case's grid: von Neumann
// analysis of the (Z, Y) system (the H equation changes slowly), over the grid's modes, to
// 1e-12. Measured: fig9 (b = 2e4) runs 1 h at 0.84 and blows up at 0.845, limit 0.8426;
// fig10 (b = 1e5) 0.93 and 0.94, limit 0.9350. 1 when every Courant number up to 1 is.
double maccormack_courant_limit(const sim::Vehicle& vehicle, int cells, double wavelength_m,
                                double damping_kg_s);

// Throws ConfigError ("... would take an estimated ...; refused before starting") when a
// case of `config` (all when `case_names` is empty; unknown names are left to the caller)
// exceeds a limit, or (also ConfigError) when maccormack's solver.courant is above the
// case's stability limit.
void check_sim_budget(const Config& config, const std::vector<std::string>& case_names,
                      const BudgetLimits& limits = {});

// The same for the configured sweep: grid size, each grid point, and the sum over the grid.
void check_sweep_budget(const Config& config, const BudgetLimits& limits = {});

}  // namespace washboard::app
