// The run budget the configuration is held to: a run or sweep that would take absurd time
// or memory (sim/cost.h), or that is above MacCormack's stability limit (sim/stability.h),
// is refused before it starts, with the estimate in the message, instead of running for
// days or being killed by the kernel's OOM killer halfway through a night. The quasi-static
// solver's work is adaptive: `washboard sim` estimates it from the road at t = 0
// (check_road_start, sim/cost.h quasi_static_work), and every run is also held to it while
// it runs (run_control: attempted steps, cell evaluations of dH/dt).
#pragma once

#include <atomic>
#include <map>
#include <string>

#include "config/config.h"
#include "sim/cost.h"
#include "sim/run_plan.h"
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
  // Quasi-static, estimated up front (check_road_start) and while it runs: cells x
  // evaluations of dH/dt. One costs about 20 ns (64
  // cells), so this is minutes of work, as max_cell_updates is for the explicit schemes; the
  // paper's cases take 9e4 [2e5x], at the largest grid (2^20 cells) about 6e9. A stiff law
  // is stopped long before, when its step size collapses (sim/quasi_static.cpp).
  double max_cell_evaluations = 2e10;
  // Quasi-static, estimated up front: CPU time on one core (cpu_seconds below), 5 min. The
  // cell-evaluation limit above is the same on every grid; an evaluation on a long road costs
  // more (its FFTs grow as log2 N, its arrays leave the cache): 4 km of sine (416 000 cells)
  // over 10 h is 1.6e10 evaluations and about 10 min, refused here.
  double max_quasi_static_cpu_s = 300;
  // A run estimated above this prints one line saying so, and how to follow it (`sim`).
  double note_cpu_s = 10;
  // The report's other-solver checks of its maps (pipeline/map_checks.h), maccormack, summed over
  // their cells and the two maps [15x the default's 6.6e9, about 45 s on one core].
  double max_check_cell_updates = 1e11;
};

// The budget's time estimates, CPU seconds on one core, calibrated on measured runs
// (docs/model.md §5): an explicit cell update (maccormack: 5.6 ns on 104 cells, 6.8 ns on
// 41 600), and a quasi-static cell evaluation per log2 of the cells (sim::QuasiStaticWork
// fft_work: 9.5, 15 and 33 ns per evaluation on 4160, 41 600 and 416 000 cells, 0.8, 1.0 and
// 1.8 ns per unit).
inline constexpr double kCellUpdate_s = 7e-9;
inline constexpr double kFftWork_s = 2e-9;
double cpu_seconds(const sim::RunPlan& explicit_run);
double cpu_seconds(const sim::QuasiStaticWork& quasi_static_run);

// "about 55 s", "about 4.1 min", "about 2.3 h".
std::string duration_text(double seconds);

// The smallest rms height of a road's initial relief the model carries, in vertical units
// g / omega0^2: 1e-6 / 2.2e-16 (double precision's rounding of the contact force F, about 1,
// is 2.2e-16; the relief must keep six digits through it).
inline constexpr double kMinRoughness_height_units = 2.2e-10;

// The limits a solver itself keeps to (sim::RunControl), with `stop` as its stop request:
// for runs the configuration does not describe whole (the report's checks, fitted laws) and
// for the quasi-static solver, whose work is known only as it goes.
sim::RunControl run_control(const std::atomic<bool>* stop, const BudgetLimits& limits = {});

// Throws ConfigError ("... would take an estimated ...; refused before starting") when a
// case of `config` (all when `case_names` is empty; unknown names are left to the caller)
// exceeds a limit, or (also ConfigError) when maccormack's solver.courant is above the
// case's stability limit.
// Returns each explicit case's estimated CPU time (cpu_seconds), by case name.
std::map<std::string, double> check_sim_budget(const Config& config,
                                               const std::vector<std::string>& case_names,
                                               const BudgetLimits& limits = {});

// The road at t = 0 (sim::quasi_static_start) held to the model and the quasi-static budget,
// before any work: ConfigError when its heights vary less than double precision carries
// through the contact force (kMinRoughness_height_units), when the road sinks faster than
// the vehicle can follow (the settlement-rate domain, docs/model.md §2.8), or, for the
// quasi-static solver, when its estimated cell evaluations (sim::quasi_static_work) exceed
// max_cell_evaluations or their estimated CPU time (cpu_seconds) max_quasi_static_cpu_s.
// `what` names the case. Returns that time for the quasi-static solver, else 0.
double check_road_start(const std::string& what, const sim::QuasiStaticStart& start,
                        const sim::Road& road, const sim::SolverOptions& solver,
                        std::size_t snapshots, std::size_t classes,
                        const BudgetLimits& limits = {});

// The same for the configured sweep: grid size, each grid point, and the sum over the grid.
void check_sweep_budget(const Config& config, const BudgetLimits& limits = {});

// The report's maccormack checks of its `maps` maps, `cells` on each (a quasi-static sweep's
// solver check): their summed cell updates against max_check_cell_updates (ConfigError).
// Returns that sum (0 for a maccormack sweep, whose check is quasi-static).
double check_solver_checks_budget(const Config& config, const std::vector<sim::Case>& cells,
                                  int maps, const BudgetLimits& limits = {});

}  // namespace washboard::app
