#include "pipeline/sensitivity.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "config/budget.h"
#include "config/softness.h"
#include "core/task_pool.h"
#include "pipeline/case_cache.h"
#include "report/paper_cases.h"

namespace washboard::app {

namespace {

struct Pending {
  Config config;  // the reading's and the amplitude's
  report::CaseRun run;
  report::SensitivityCell cell;
};

// The solver of a run at road time T: quasi-static on the paper's grid, outputs at the
// report's spacing.
sim::SolverOptions sensitivity_solver(const Config& config, double T) {
  sim::SolverOptions solver = config.solver;
  solver.method = sim::Method::kQuasiStatic;
  solver.grid = sim::Grid::kPerWavelength;
  solver.duration_s = T;
  const double spacing_s = config.solver.duration_s / config.solver.outputs;
  solver.outputs = static_cast<int>(std::max(2.0, std::round(T / spacing_s)));
  return solver;
}

}  // namespace

void check_sensitivity_budget(const Config& config) {
  if (!config.sensitivity.enabled) return;
  Config longest = config;
  longest.solver = sensitivity_solver(config, config.sensitivity.durations_s.back());
  longest.road.length_m = 0;
  longest.road.initial_amplitude_m = config.sensitivity.amplitudes_m.back();
  longest.cases.clear();
  for (const report::PaperCase& p : report::paper_cases())
    longest.cases.push_back({p.name, p.wavelength_m, p.damping_kg_s, {}});
  check_sim_budget(longest, {});
}

void stage_sensitivity(report::Facts& data, const Config& config, const core::FileCache& cache,
                       int jobs) {
  const SensitivityConfig& design = config.sensitivity;
  if (!design.enabled) return;
  report::Sensitivity& s = data.sensitivity;
  s.amplitudes_m = design.amplitudes_m;
  s.durations_s = design.durations_s;
  const sim::SoftnessLaw law = vehicle_softness(config);
  std::vector<Pending> pending;
  for (sim::SoftnessArgument reading :
       {sim::SoftnessArgument::kHeight, sim::SoftnessArgument::kSettlement}) {
    for (double h0 : design.amplitudes_m) {
      for (const report::PaperCase& p : report::paper_cases()) {
        for (double T : design.durations_s) {
          Pending one{config, {}, {}};
          one.config.road.softness_argument = reading;
          one.config.road.initial_amplitude_m = h0;
          one.config.road.length_m = 0;
          const sim::SolverOptions solver = sensitivity_solver(config, T);
          const sim::Case c{p.name, p.wavelength_m, p.damping_kg_s, {}};
          one.run = {p.name, "sensitivity", law, solver, c, {}, false};
          one.cell = {reading, h0, T, p.name, p.damping_kg_s, p.stated, {}, 0, {}};
          pending.push_back(std::move(one));
        }
      }
    }
  }
  std::vector<std::function<void()>> tasks;
  for (Pending& p : pending)
    tasks.push_back([&p, &cache] { run_recorded(p.run, p.config, cache); });
  core::run_parallel(tasks, jobs);
  for (Pending& p : pending) {
    p.cell.outcome = p.run.outcome;
    if (!p.run.outcome.failed) {
      p.cell.phase = p.run.result.phase;
      p.cell.growth_ratio = p.run.result.growth_ratio;
    }
    s.cells.push_back(p.cell);
  }
  s.ran = true;
}

}  // namespace washboard::app
