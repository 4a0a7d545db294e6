#include "pipeline/map_checks.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "config/budget.h"
#include "sim/grid.h"
#include "sim/solver.h"

namespace washboard::app {

namespace {

// Runs the map's cells at `picked` (per axis) with `check`'s solver options and method.
void run_check(report::MapCheck& out, const report::PhaseMap& map, Config check,
               const std::vector<std::vector<std::size_t>>& picked, const SweepRunOptions& options,
               const std::string& out_dir) {
  for (std::size_t a = 0; a < check.sweep.axes.size(); ++a) {
    check.sweep.axes[a].values.clear();
    for (std::size_t i : picked[a]) check.sweep.axes[a].values.push_back(map.axis_values[a][i]);
  }
  // The map's cell index of each subgrid cell, in the subgrid's grid order (first axis
  // slowest, as the map's).
  std::vector<std::size_t> cells{0};
  for (std::size_t a = 0; a < picked.size(); ++a) {
    std::vector<std::size_t> next;
    for (std::size_t base : cells) {
      for (std::size_t i : picked[a]) next.push_back(base * map.axis_values[a].size() + i);
    }
    cells = std::move(next);
  }
  out.cells = cells;
  try {
    check_sweep_budget(check);
    SweepOutcome s = compute_sweep(check, options, out_dir);
    out.runs = std::move(s.result.cells);
  } catch (const ConfigError& e) {
    out.outcome = {true, e.what()};
  } catch (const sim::SolverError& e) {
    out.outcome = {true, e.what()};
  }
}

}  // namespace

std::vector<std::size_t> every_nth_index(std::size_t n, int k) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(k)) out.push_back(i);
  if (n > 0 && out.back() != n - 1) out.push_back(n - 1);
  return out;
}

// Away from the map's edges, where its corners are the least interesting cells.
std::vector<std::size_t> centred_indices(std::size_t n, int p) {
  std::vector<std::size_t> out;
  const std::size_t count = std::min<std::size_t>(n, static_cast<std::size_t>(p));
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t index = (2 * i + 1) * n / (2 * count);
    if (out.empty() || out.back() != index) out.push_back(index);
  }
  return out;
}

bool is_wavelength_damping(const std::vector<std::string>& parameters) {
  return parameters.size() == 2 && parameters[0] == "wavelength_m" &&
         parameters[1] == "damping_kg_s";
}

std::vector<std::vector<std::size_t>> low_damping_picks(
    const std::vector<std::string>& parameters, const std::vector<std::vector<double>>& values,
    const Config& config) {
  const int count = config.sweep.solver_check_low_damping;
  if (count <= 0 || !is_wavelength_damping(parameters)) return {};
  const std::vector<double>& rows = values[0];
  const double stripe = 2 * sim::resonance_wavelength_m(config.vehicle);
  std::size_t row = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (std::fabs(rows[i] - stripe) < std::fabs(rows[row] - stripe)) row = i;
  }
  // The dampings in increasing order: the axis may list them in any.
  std::vector<std::size_t> columns(values[1].size());
  for (std::size_t j = 0; j < columns.size(); ++j) columns[j] = j;
  std::stable_sort(columns.begin(), columns.end(),
                   [&](std::size_t a, std::size_t b) { return values[1][a] < values[1][b]; });
  columns.resize(std::min(columns.size(), static_cast<std::size_t>(count)));
  std::sort(columns.begin(), columns.end());
  return {{row}, columns};
}

std::vector<sim::Case> solver_check_cases(const Config& config) {
  std::vector<std::string> parameters;
  std::vector<std::vector<double>> values;
  for (const sim::SweepAxis& axis : config.sweep.axes) {
    parameters.push_back(axis.parameter);
    values.push_back(axis.values);
  }
  std::vector<sim::Case> out;
  if (!is_wavelength_damping(parameters)) return out;
  std::vector<std::pair<std::size_t, std::size_t>> cells;
  for (std::size_t i : centred_indices(values[0].size(), config.sweep.solver_check_points)) {
    for (std::size_t j : centred_indices(values[1].size(), config.sweep.solver_check_points))
      cells.push_back({i, j});
  }
  const auto low = low_damping_picks(parameters, values, config);
  if (!low.empty()) {
    for (std::size_t j : low[1]) {
      if (std::find(cells.begin(), cells.end(), std::pair{low[0][0], j}) == cells.end())
        cells.push_back({low[0][0], j});
    }
  }
  for (const auto& [i, j] : cells) out.push_back({"solver check", values[0][i], values[1][j], {}});
  return out;
}

void check_phase_map(report::PhaseMap& map, const Config& config, const SweepRunOptions& options,
                     const std::string& out_dir) {
  map.grid = config.solver.grid;
  const std::size_t axes = map.axis_values.size();
  std::vector<std::vector<std::size_t>> fine(axes), other(axes);
  for (std::size_t a = 0; a < axes; ++a) {
    fine[a] = every_nth_index(map.axis_values[a].size(), config.sweep.refine_every);
    other[a] = centred_indices(map.axis_values[a].size(), config.sweep.solver_check_points);
  }

  Config refined = config;
  refined.solver.cells *= 2;
  refined.solver.resonance_cells *= 2;
  map.refined.what = "the grid refined by 2";
  run_check(map.refined, map, refined, fine, options, out_dir);

  Config solver = config;
  solver.sweep.method = config.sweep.method == sim::Method::kQuasiStatic
                            ? sim::Method::kMacCormack
                            : sim::Method::kQuasiStatic;
  map.solvers.what = sim::to_string(solver.sweep.method);
  run_check(map.solvers, map, solver, other, options, out_dir);
  // Where the quasi-static solver is least trusted; one check with the centre's, so that the
  // page, summary.json and the labels treat every other-solver cell alike.
  const std::vector<std::vector<std::size_t>> low =
      low_damping_picks(map.parameters, map.axis_values, config);
  if (!low.empty() && !map.solvers.outcome.failed) {
    report::MapCheck more;
    run_check(more, map, solver, low, options, out_dir);
    for (std::size_t i = 0; i < more.cells.size() && i < more.runs.size(); ++i) {
      const std::size_t cell = more.cells[i];
      if (std::find(map.solvers.cells.begin(), map.solvers.cells.end(), cell) !=
          map.solvers.cells.end())
        continue;
      map.solvers.cells.push_back(cell);
      map.solvers.runs.push_back(more.runs[i]);
    }
    if (more.outcome.failed) map.solvers = std::move(more);  // a failed check has no runs
  }
  if (config.sweep.method == sim::Method::kQuasiStatic)
    map.quasi_static_min_gamma = kQuasiStaticMinGamma;

  if (config.solver.grid != sim::Grid::kPerWavelength) {
    Config paper = config;
    paper.solver.grid = sim::Grid::kPerWavelength;
    std::vector<std::vector<std::size_t>> all(axes);
    for (std::size_t a = 0; a < axes; ++a) all[a] = every_nth_index(map.axis_values[a].size(), 1);
    report::MapCheck whole;
    run_check(whole, map, paper, all, options, out_dir);
    for (const sim::SweepCell& c : whole.runs) map.paper_grid.push_back(c.phase);
    map.paper_grid_outcome = whole.outcome;
  }

  map.labels.clear();
  for (const sim::SweepCell& c : map.result.cells) map.labels.push_back(c.phase);
  for (const report::MapCheck* check : {&map.refined, &map.solvers}) {
    for (std::size_t i = 0; i < check->runs.size(); ++i) {
      sim::Phase& label = map.labels[check->cells[i]];
      label = sim::agreed_phase(label, check->runs[i].phase);
    }
  }
}

}  // namespace washboard::app
