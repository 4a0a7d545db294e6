// A run's inputs checked and its plan made, once (docs/architecture.md, "sim's contracts").
//
// invalid_reason says why a run's inputs cannot be run (the ranges of sim/parameters.h and
// the combinations the solvers refuse), or "" when they can. plan_run derives from valid
// inputs everything a run's size follows from: the grid (sim/grid.h), the dimensionless
// cell and time step the solvers march with, the step count, the memory, and on request
// MacCormack's Courant limit. The budget (config/budget.cpp), the model the solvers run
// (sim/detail/model.cpp make_model) and the case JSON (sim/case_json.cpp) all read this one
// plan, so that what is checked is what runs.
//
// A new method adds its case to plan_run's switch (run_plan.cpp): whether its steps are
// known in advance, its time step and the working arrays it keeps.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/parameters.h"

namespace washboard::sim {

// Why these inputs cannot be run, or "" when they can: one line, naming the input as the
// configuration spells it ("solver.courant must be in (0, 1] (got 1.5)"). The order is the
// solvers' (traffic and method first, then the road's grid, then each range). Every entry
// point of the solvers (run_case, run_traffic, run_sweep's cells, quasi_static_start)
// throws std::invalid_argument with this text.
std::string invalid_reason(const std::vector<VehicleClass>& traffic, const Road& road,
                           const SolverOptions& options, const Case& c);

struct RunPlan {
  Method method = Method::kMacCormack;
  std::size_t classes = 1;  // vehicle classes updated on every cell (1: one vehicle)
  // The vehicle the grid and an explicit step are set by (sim/grid.h envelope_vehicle).
  Vehicle envelope;

  // The grid (sim/grid.h road_grid): `cells` over `road_length_m`, x_j = j road_length_m /
  // cells. A sine road holds `wavelengths` wavelengths of `cells_per_wavelength` cells each
  // (grid_cells); both 0 for a random or measured road.
  int cells = 0;
  double road_length_m = 0;
  int wavelengths = 0;
  int cells_per_wavelength = 0;
  double cell_m() const { return road_length_m / cells; }

  // The first class's units (sim/detail/model.h): time 1 / omega0 [s], horizontal length
  // v / omega0 [m], vertical length g / omega0^2 [m]; the road and its cell in them.
  double time_unit_s = 0, length_unit_m = 0, height_unit_m = 0;
  double length = 0;               // road_length_m / length_unit_m
  double dx = 0;                   // length / cells
  double fastest_speed_ratio = 1;  // the fastest class's speed over the first's

  // Explicit schemes (maccormack, heun-central): a fixed step count, known before the run.
  // The quasi-static solver's steps are adaptive (sim/cost.h quasi_static_work).
  bool steps_known = false;
  double dt_max = 0;  // dimensionless: courant dx / fastest_speed_ratio
  // At most this many steps (the solver's count, explicit_steps, is at most `outputs +
  // snapshots` fewer: each output and snapshot time shortens one step to land on it):
  //   ceil(duration_s v cells / (courant wavelength)) + outputs + snapshots,
  // v the envelope's speed, over one wavelength of a sine, else over the road.
  double steps = 0;
  double cell_updates = 0;  // steps x cells x classes
  // The CPU time of one cell update in MacCormack's (config/budget.h kCellUpdate_s): 1 but for
  // the characteristics, whose update is RK4 sub-steps of the vehicle and the road's points.
  double cost_per_cell_update = 1;

  double memory_bytes = 0;  // estimated peak, results included: an upper bound
  // Road spectra are kept (sim/solver.h RoadSpectra): every road but one wavelength of a sine.
  bool keep_spectra = false;

  // MacCormack's stability limit on this grid (sim/stability.h) at the least damping of the
  // classes, when plan_run was asked for it (it costs milliseconds); 1 for the other methods.
  std::optional<double> courant_limit;
  double least_damping_kg_s = 0;
};

// The plan of valid inputs (invalid_reason empty; otherwise cells may be 0 and the rest
// meaningless). `courant_limit`: also compute RunPlan::courant_limit.
RunPlan plan_run(const std::vector<VehicleClass>& traffic, const Road& road,
                 const SolverOptions& options, const Case& c, bool courant_limit = false);
// One vehicle with the case's damping.
RunPlan plan_run(const Vehicle& vehicle, const Road& road, const SolverOptions& options,
                 const Case& c, bool courant_limit = false);

// The steps an explicit scheme takes through `events` (dimensionless, increasing): equal
// steps of at most plan.dt_max between two events, at least one. What the solvers march
// (sim/detail/explicit_march.h) and their RunControl budget counts.
long long explicit_steps(const RunPlan& plan, const std::vector<double>& events);

}  // namespace washboard::sim
