#include "pipeline/grading.h"

#include <algorithm>
#include <functional>

#include "config/budget.h"
#include "config/softness.h"
#include "core/task_pool.h"
#include "pipeline/case_cache.h"
#include "report/paper_cases.h"

namespace washboard::app {

namespace {

// A reading's run of the paper's case at `speed`: as the readings' runs are made
// (report.cpp stage_cases), quasi-static on the paper's grid, one wavelength.
Config grading_config(const Config& config, sim::SoftnessArgument reading, double speed_m_s) {
  Config c = config;
  c.road.softness_argument = reading;
  c.road.length_m = 0;
  c.vehicle.speed_m_s = speed_m_s;
  return c;
}

sim::SolverOptions grading_solver(const Config& config) {
  sim::SolverOptions quasi = config.solver;
  quasi.method = sim::Method::kQuasiStatic;
  quasi.grid = sim::Grid::kPerWavelength;
  return quasi;
}

struct Pending {
  Config config;
  report::CaseRun run;
  std::size_t row = 0;
};

}  // namespace

const std::vector<double>& grading_volumes() {
  static const std::vector<double> v = {50, 100, 250, 500, 1000};
  return v;
}

const std::vector<double>& grading_figure_volumes() {
  static const std::vector<double> v = {50, 1000};
  return v;
}

std::vector<double> grading_speeds(const Config& config) {
  std::vector<double> v = {5, 10, 15, 20};
  if (std::find(v.begin(), v.end(), config.vehicle.speed_m_s) == v.end())
    v.push_back(config.vehicle.speed_m_s);
  std::sort(v.begin(), v.end());
  return v;
}

void check_grading_budget(const Config& config) {
  const std::vector<double> speeds = grading_speeds(config);
  for (double v : {speeds.front(), speeds.back()}) {
    Config c = grading_config(config, config.road.softness_argument, v);
    c.solver = grading_solver(config);
    c.cases.clear();
    for (const report::PaperCase& p : report::paper_cases())
      c.cases.push_back({p.name, p.wavelength_m, p.damping_kg_s, {}});
    check_sim_budget(c, {});
  }
}

void stage_grading(report::Facts& data, const Config& config, const core::FileCache& cache,
                   int jobs) {
  report::Grading& g = data.grading;
  g.volumes = grading_volumes();
  g.figure_volumes = grading_figure_volumes();
  g.speeds_m_s = grading_speeds(config);
  const sim::SoftnessLaw law = vehicle_softness(config);
  std::vector<Pending> pending;
  for (sim::SoftnessArgument reading :
       {sim::SoftnessArgument::kHeight, sim::SoftnessArgument::kSettlement}) {
    for (const report::PaperCase& p : report::paper_cases()) {
      for (double v : g.speeds_m_s) {
        report::GradingRun row;
        row.reading = reading;
        row.name = p.name;
        row.wavelength_m = p.wavelength_m;
        row.damping_kg_s = p.damping_kg_s;
        row.stated = p.stated;
        row.speed_m_s = v;
        const report::ReadingRun* same = nullptr;
        for (const report::ReadingRun& r : data.readings) {
          if (r.reading == reading && r.run.name == p.name) same = &r;
        }
        if (same && v == config.vehicle.speed_m_s) {
          row.reused = true;
          row.outcome = same->run.outcome;
          if (!row.outcome.failed) {
            row.t_s = same->run.result.t_s;
            row.amplitude_m = same->run.result.amplitude_m;
            row.phase = same->run.result.phase;
          }
        } else {
          const sim::Case c{p.name, p.wavelength_m, p.damping_kg_s, {}};
          pending.push_back({grading_config(config, reading, v),
                             {p.name, "grading", law, grading_solver(config), c, {}, false},
                             g.runs.size()});
        }
        g.runs.push_back(std::move(row));
      }
    }
  }
  std::vector<std::function<void()>> tasks;
  for (Pending& p : pending)
    tasks.push_back([&p, &cache] { run_recorded(p.run, p.config, cache); });
  core::run_parallel(tasks, jobs);
  for (Pending& p : pending) {
    report::GradingRun& row = g.runs[p.row];
    row.outcome = p.run.outcome;
    if (row.outcome.failed) continue;
    row.t_s = p.run.result.t_s;
    row.amplitude_m = p.run.result.amplitude_m;
    row.phase = p.run.result.phase;
  }
  g.added_runs = static_cast<int>(pending.size());
  g.ran = true;
}

}  // namespace washboard::app
