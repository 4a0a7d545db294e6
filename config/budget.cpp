#include "config/budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/number_text.h"
#include "sim/cost.h"
#include "sim/grid.h"
#include "sim/run_plan.h"

namespace washboard::app {

namespace {

std::string sci(double v) {
  return core::formatted("%.3g", v);
}

std::string bytes(double v) {
  return v >= 1e9 ? core::formatted("%.3g GB", v / 1e9) : core::formatted("%.3g MB", v / 1e6);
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
    case sim::Method::kCharacteristics:
      return "characteristics";
  }
  return "?";
}

std::string courant_text(double v) {
  return core::formatted("%.3f", std::floor(v * 1000) / 1000);
}

// What the step-count hint may say about the Courant number: only a raise that still runs.
std::string courant_advice(const sim::SolverOptions& solver, double limit) {
  if (solver.method != sim::Method::kMacCormack || !(limit > 1.05 * solver.courant)) return "";
  return ", raise solver.courant (up to " + courant_text(limit) + ", its stability limit here)";
}

// One line: what would be run, the estimate, the limit it breaks, and what to change.
[[noreturn]] void refuse(const std::string& what, const std::string& estimate,
                         const std::string& limit, const std::string& advice) {
  throw ConfigError(what + " would take an estimated " + estimate + " (limit " + limit +
                    "): refused before starting; " + advice);
}

// The Courant number above which MacCormack amplifies some mode of the grid every step
// (and so blows up), and the refusal of a run above it. An undamped case (b = 0) has no
// stable Courant number at all: the scheme's error on the free oscillation of Z grows.
void check_courant(const std::string& what, const sim::SolverOptions& solver, double limit,
                   double damping_kg_s) {
  if (solver.method != sim::Method::kMacCormack || solver.courant <= limit) return;
  if (damping_kg_s == 0) {
    throw ConfigError(what +
                      ": maccormack is unstable at every solver.courant without damping "
                      "(damping_kg_s = 0: the scheme amplifies the undamped oscillation of Z "
                      "each step); give the case a damping > 0 or use solver.method = "
                      "\"quasi-static\"");
  }
  throw ConfigError(what + ": solver.courant = " + sci(solver.courant) +
                    " is above the scheme's stability limit " + courant_text(limit) +
                    " here (von Neumann analysis of the grid; above it the run blows up); lower "
                    "solver.courant");
}

void check_run(const std::string& what, const sim::SolverOptions& solver, const sim::RunPlan& e,
               const BudgetLimits& limits, double courant_limit = 1) {
  if (e.cells > limits.max_cells) {
    refuse(what,
           sci(e.cells) + " grid cells" +
               (e.steps_known ? " x " + sci(e.steps) + " steps" : std::string()) + " and " +
               bytes(e.memory_bytes),
           sci(limits.max_cells) + " cells",
           "lower solver.cells or solver.resonance_cells, or shorten the road (road.length_m; "
           "for a random or measured road also road.n_max_cycles_per_m)");
  }
  if (solver.outputs > limits.max_outputs) {
    refuse(what, sci(solver.outputs) + " output samples", sci(limits.max_outputs),
           "lower solver.outputs");
  }
  if (e.steps_known && !(e.steps <= limits.max_steps)) {
    refuse(what, sci(e.steps) + " steps (" + sci(e.cell_updates) + " cell updates)",
           sci(limits.max_steps) + " steps",
           "lower solver.duration_s or solver.cells" + courant_advice(solver, courant_limit) +
               ", or use solver.method = \"quasi-static\"");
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

double cpu_seconds(const sim::RunPlan& explicit_run) {
  return explicit_run.cell_updates * explicit_run.cost_per_cell_update * kCellUpdate_s;
}

double cpu_seconds(const sim::QuasiStaticWork& quasi_static_run) {
  return quasi_static_run.fft_work * kFftWork_s;
}

std::string duration_text(double seconds) {
  char buffer[48];
  if (!std::isfinite(seconds)) return "without end";
  if (seconds < 90) {
    std::snprintf(buffer, sizeof buffer, "about %.2g s", seconds);
  } else if (seconds < 5400) {
    std::snprintf(buffer, sizeof buffer, "about %.2g min", seconds / 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "about %.2g h", seconds / 3600);
  }
  return buffer;
}

sim::RunControl run_control(const std::atomic<bool>* stop, const BudgetLimits& limits) {
  sim::RunControl control;
  control.stop = stop;
  control.max_steps = limits.max_steps;
  control.max_cell_updates = limits.max_cell_updates;
  control.max_cell_evaluations = limits.max_cell_evaluations;
  return control;
}

namespace {

sim::Vehicle traffic_envelope(const Config& config) {
  if (config.traffic.empty()) return config.vehicle;
  std::vector<sim::VehicleClass> classes;
  for (const TrafficClass& k : config.traffic)
    classes.push_back({k.name, k.vehicle, 0, k.share, {}});
  return sim::envelope_vehicle(classes);
}

// The classes of a case as the run has them, but for their laws (which no plan reads): the
// one vehicle with the case's damping, or each class with its own or the case's.
std::vector<sim::VehicleClass> case_classes(const Config& config, const sim::Case& c) {
  if (config.traffic.empty()) {
    return std::vector<sim::VehicleClass>(
        1, sim::VehicleClass{"", config.vehicle, c.damping_kg_s, 1.0, {}});
  }
  std::vector<sim::VehicleClass> classes;
  for (const TrafficClass& k : config.traffic) {
    classes.push_back({k.name, k.vehicle, k.damping_kg_s.value_or(c.damping_kg_s), k.share, {}});
  }
  return classes;
}

// Whether an axis naming `axis_class` sets the configured class called `name` (its own
// name, or its speed distribution's).
bool class_named(const Config& config, const std::string& name, const std::string& axis_class) {
  for (const TrafficClass& k : config.traffic) {
    if (k.name == name) return k.named(axis_class);
  }
  return false;
}

}  // namespace

std::map<std::string, double> check_sim_budget(const Config& config,
                                               const std::vector<std::string>& case_names,
                                               const BudgetLimits& limits) {
  std::map<std::string, double> cpu_s;
  for (const sim::Case& c : config.cases) {
    if (!case_names.empty() &&
        std::find(case_names.begin(), case_names.end(), c.name) == case_names.end()) {
      continue;
    }
    // The run's own plan: a traffic's grid and step are its most demanding class's (sim/grid.h
    // envelope_vehicle); every class updates its own vertical state on each cell.
    const std::vector<sim::VehicleClass> classes = case_classes(config, c);
    const sim::RunPlan plan = sim::plan_run(classes, config.road, config.solver, c, true);
    const std::string what = "case \"" + c.name + "\" (" + method_name(config.solver.method) + ")";
    const double limit = *plan.courant_limit;
    // The size first: a Courant limit computed on an absurd grid means nothing.
    check_run(what, config.solver, plan, limits, limit);
    check_courant(what, config.solver, limit, plan.least_damping_kg_s);
    if (plan.steps_known) cpu_s[c.name] = cpu_seconds(plan);
  }
  return cpu_s;
}

void check_sweep_budget(const Config& config, const BudgetLimits& limits) {
  if (config.sweep.axes.empty()) return;
  sim::SolverOptions solver = config.solver;
  solver.method = config.sweep.method;
  const std::string what = std::string("the sweep (") + method_name(solver.method) + ")";

  double grid = 1;
  for (const sim::SweepAxis& axis : config.sweep.axes)
    grid *= static_cast<double>(axis.values.size());
  if (!(grid <= limits.max_sweep_cells)) {
    refuse(what, sci(grid) + " grid points", sci(limits.max_sweep_cells) + " grid points",
           "lower the sweep counts");
  }

  for (const sim::SweepAxis& axis : config.sweep.axes) {
    if (axis.parameter != "wavelength_m") continue;
    for (double v : axis.values) {
      if (sim::road_wavelengths(config.road, v) == 0) {
        throw ConfigError(sim::road_length_refusal(config.road.length_m, "the swept", v));
      }
    }
  }
  // Cells and steps depend on the wavelength, speed and omega0 only (sim/grid.h, sim/cost.h):
  // the estimate runs over the product of those axes, the others multiply it. A traffic's
  // grid and step are its most demanding class's: its classes at every value their axes
  // take make one envelope (sim::envelope_vehicle), and each class updates every cell.
  std::vector<sim::Vehicle> vehicles{traffic_envelope(config)};
  std::vector<double> wavelengths{config.cases.empty() ? 1.0 : config.cases.front().wavelength_m};
  double others = 1;
  double case_damping = config.cases.empty() ? 2.0e4 : config.cases.front().damping_kg_s;
  double class_damping = HUGE_VAL;  // the least of the classes' own
  double maximum_mass = config.vehicle.mass_kg;
  std::vector<sim::VehicleClass> swept;  // every class at every value of its axes
  for (const TrafficClass& k : config.traffic) {
    swept.push_back({k.name, k.vehicle, 0, k.share, {}});
    maximum_mass = std::max(maximum_mass, k.vehicle.mass_kg);
    if (k.damping_kg_s) class_damping = std::min(class_damping, *k.damping_kg_s);
  }
  for (const sim::SweepAxis& axis : config.sweep.axes) {
    const auto [lo, hi] = std::minmax_element(axis.values.begin(), axis.values.end());
    if (!axis.vehicle_class.empty()) {
      others *= static_cast<double>(axis.values.size());
      if (axis.parameter == "damping_kg_s") class_damping = std::min(class_damping, *lo);
      if (axis.parameter == "mass_kg") maximum_mass = std::max(maximum_mass, *hi);
      if (axis.parameter != "speed_m_s" && axis.parameter != "omega0_rad_s") continue;
      const std::size_t n = swept.size();
      for (std::size_t i = 0; i < n; ++i) {
        if (!class_named(config, swept[i].name, axis.vehicle_class)) continue;
        for (double value : axis.values) {
          sim::VehicleClass k = swept[i];
          (axis.parameter == "speed_m_s" ? k.vehicle.speed_m_s : k.vehicle.omega0_rad_s) = value;
          swept.push_back(k);
        }
      }
      vehicles = {sim::envelope_vehicle(swept)};
    } else if (axis.parameter == "wavelength_m") {
      wavelengths = axis.values;
    } else if (axis.parameter == "speed_m_s" || axis.parameter == "omega0_rad_s") {
      std::vector<sim::Vehicle> product;
      for (const sim::Vehicle& v : vehicles) {
        for (double value : axis.values) {
          sim::Vehicle w = v;
          (axis.parameter == "speed_m_s" ? w.speed_m_s : w.omega0_rad_s) = value;
          product.push_back(w);
        }
      }
      vehicles = std::move(product);
    } else {
      others *= static_cast<double>(axis.values.size());
      if (axis.parameter == "damping_kg_s") case_damping = *lo;
      if (axis.parameter == "mass_kg") maximum_mass = *hi;
    }
  }
  const double minimum_damping = std::min(case_damping, class_damping);
  const double classes = std::max<double>(1, config.traffic.size());
  // The slowest point alone must be within a single run's limits; MacCormack's least stable
  // point is the coarsest grid (largest dx in units of v / omega0) with the least damping
  // (Gamma = b / (2 M w0)).
  sim::RunPlan worst;
  double updates = 0, coarsest = 0, courant_limit = 1;
  sim::Vehicle corner = config.vehicle;
  sim::Case corner_case;
  for (const sim::Vehicle& v : vehicles) {
    for (double wavelength_m : wavelengths) {
      sim::Case c;
      c.wavelength_m = wavelength_m;
      sim::RunPlan e = sim::plan_run(v, config.road, solver, c);
      e.cell_updates *= classes;
      if (worst.cells == 0 || e.cell_updates > worst.cell_updates ||
          (e.cell_updates == worst.cell_updates && e.cells > worst.cells)) {
        worst = e;
      }
      updates += others * e.cell_updates;
      if (e.dx > coarsest) {  // in units of v / omega0, as the run's
        coarsest = e.dx;
        corner = v;
        corner_case = c;
      }
    }
  }
  if (solver.method == sim::Method::kMacCormack) {
    corner.mass_kg = maximum_mass;  // the grid does not depend on the mass
    corner_case.damping_kg_s = minimum_damping;
    courant_limit = *sim::plan_run(corner, config.road, solver, corner_case, true).courant_limit;
    check_courant(what + " at its least damped, coarsest point", solver, courant_limit,
                  minimum_damping);
  }
  check_run(what + " at its slowest point", solver, worst, limits, courant_limit);

  if (worst.steps_known && !(updates <= limits.max_sweep_cell_updates)) {
    refuse(what, sci(updates) + " cell updates over " + sci(grid) + " grid points",
           sci(limits.max_sweep_cell_updates) + " cell updates",
           "lower the sweep counts, solver.duration_s or solver.cells, or use "
           "sweep.method = \"quasi-static\"");
  }
}

double check_solver_checks_budget(const Config& config, const std::vector<sim::Case>& cells,
                                  int maps, const BudgetLimits& limits) {
  if (config.sweep.method != sim::Method::kQuasiStatic) return 0;
  sim::SolverOptions solver = config.solver;
  solver.method = sim::Method::kMacCormack;
  double updates = 0;
  for (const sim::Case& c : cells) {
    updates += maps * sim::plan_run(config.vehicle, config.road, solver, c).cell_updates;
  }
  if (!(updates <= limits.max_check_cell_updates)) {
    refuse("the report's maccormack checks of its phase maps",
           sci(updates) + " cell updates over " + std::to_string(cells.size() * maps) + " cells",
           sci(limits.max_check_cell_updates) + " cell updates",
           "lower sweep.solver_check_points or sweep.solver_check_low_damping, or "
           "solver.duration_s");
  }
  return updates;
}

namespace {

// The fastest settlement the model describes, in static deflections g / omega0^2 per response
// time 1 / omega0 (docs/model.md §2.8): beyond it the road sinks faster than the vehicle's
// spring can follow it.
constexpr double kMaxSettlement = 1.0;

void check_roughness(const std::string& what, const sim::QuasiStaticStart& start,
                     const sim::Road& road) {
  // The road's relief enters the contact force F = 1 + H - Z, which is about 1: a relief
  // below this many vertical units is lost in F's rounding to more than 1e-6 of itself. Only
  // the sine may be flat (h0 = 0); a random or measured road of no relief is one whose
  // heights underflowed (road.rms_m = 1e-300).
  const double floor_m = kMinRoughness_height_units * start.height_unit_m;
  const bool may_be_flat = road.initial == sim::RoadInitial::kSine;
  if ((start.rms_m > 0 || !may_be_flat) && !(start.rms_m >= floor_m)) {
    throw ConfigError(what + ": the road's initial rms height " + sci(start.rms_m) +
                      " m is below " + sci(floor_m) +
                      " m, what double precision carries through the contact force (F = 1 + "
                      "H - Z, about 1, rounds to 2.2e-16: a relief under 2.2e-10 g / omega0^2 "
                      "keeps fewer than 6 digits); give a rougher road or a flat one (0)");
  }
}

void check_settlement(const std::string& what, const sim::QuasiStaticStart& start) {
  const double per_response = start.settlement_rate_m_s * start.time_unit_s / start.height_unit_m;
  if (per_response <= kMaxSettlement) return;
  throw ConfigError(
      what + ": the road is too rough for the model: at its heights (up to " +
      sci(1e3 * start.max_height_m) + " mm, slopes up to " + sci(start.max_slope) +
      ") the softness law makes it sink at up to " + sci(start.settlement_rate_m_s) + " m/s, " +
      sci(per_response) +
      " static deflections g / omega0^2 per response time 1 / omega0, faster than the vehicle "
      "can follow (the limit is 1, docs/model.md §2.8); give a smoother road (road.iso_class, "
      "road.gd_n0_m3), leave out its longest waves (a higher road.n_min_cycles_per_m) or use "
      "road.softness_argument = \"settlement\"");
}

}  // namespace

double check_road_start(const std::string& what, const sim::QuasiStaticStart& start,
                        const sim::Road& road, const sim::SolverOptions& solver,
                        std::size_t snapshots, std::size_t classes, const BudgetLimits& limits) {
  check_roughness(what, start, road);
  if (road.initial != sim::RoadInitial::kSine) check_settlement(what, start);
  if (solver.method != sim::Method::kQuasiStatic) return 0;
  const sim::QuasiStaticWork w = sim::quasi_static_work(start, solver, snapshots, classes);
  const double cpu_s = cpu_seconds(w);
  if (w.cell_evaluations <= limits.max_cell_evaluations && cpu_s <= limits.max_quasi_static_cpu_s)
    return cpu_s;
  const std::string why =
      w.stiffness_bound
          ? "; its stiffest cell relaxes at " + sci(start.stiffness_per_s) +
                " /s, which holds Dormand-Prince's step below " + sci(3.3 / start.stiffness_per_s) +
                " s on " + std::to_string(start.cells) +
                " cells, more stiff cells than the Rosenbrock or implicit integrator takes over"
          : "";
  // The time first: on a long road it binds long before the evaluations do.
  const bool too_long = !(cpu_s <= limits.max_quasi_static_cpu_s);
  refuse(what,
         sci(w.steps) + " steps (" + sci(w.cell_evaluations) + " cell evaluations of dH/dt on " +
             std::to_string(start.cells) + " cells, " + duration_text(cpu_s) + " of CPU" + why +
             ")",
         too_long ? sci(limits.max_quasi_static_cpu_s) + " s of CPU"
                  : sci(limits.max_cell_evaluations) + " cell evaluations",
         "lower solver.duration_s, or shorten the road or narrow its band (fewer cells)");
}

}  // namespace washboard::app
