#include "app/map_checks.h"

#include <stdexcept>
#include <vector>

#include "app/budget.h"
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
