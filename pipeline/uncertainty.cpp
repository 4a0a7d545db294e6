#include "pipeline/uncertainty.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "config/budget.h"
#include "config/softness.h"
#include "core/interrupt.h"
#include "core/number_text.h"
#include "core/task_pool.h"
#include "fit/law_samples.h"
#include "pipeline/case_cache.h"
#include "pipeline/code_identity.h"
#include "sim/sweep.h"

namespace washboard::app {

namespace {

int phase_index(sim::Phase p) {
  return p == sim::Phase::kCorrugated ? 0 : p == sim::Phase::kFlattened ? 1 : 2;
}

// The coarse map's sweep for one law.
sim::SweepInputs coarse_inputs(const Config& config, const sim::SoftnessLaw& law,
                               const std::vector<sim::SweepAxis>& axes) {
  sim::SweepInputs inputs;
  inputs.vehicle = config.vehicle;
  inputs.road = config.road;
  inputs.law = law;
  inputs.solver = config.solver;
  inputs.solver.method = config.sweep.method;
  inputs.base.wavelength_m = config.cases.front().wavelength_m;
  inputs.base.damping_kg_s = config.cases.front().damping_kg_s;
  inputs.axes = axes;
  return inputs;
}

// Runs it in this process; throws sim::SolverError when a cell fails.
sim::SweepResult coarse_run(const sim::SweepInputs& inputs, const SweepRunOptions& run) {
  sim::SweepOptions options;
  options.jobs = run.jobs;
  options.cache_dir = run.use_cache ? run.cache_dir : "";
  options.cache_salt = sim_code_identity();
  options.stop = &core::interrupt_flag();
  options.budget = run_control(nullptr);
  sim::SweepResult result = sim::run_sweep(inputs, options);
  if (result.interrupted) throw core::Interrupted("interrupted: uncertainty map");
  return result;
}

// What every uncertainty run says of itself: the configuration's draws, the sweep's solver
// and reading, the map's axes.
report::Uncertainty uncertainty_of(const Config& config, const std::vector<sim::SweepAxis>& axes) {
  report::Uncertainty out;
  out.ran = true;
  out.source = config.uncertainty.source;
  out.seed = config.uncertainty.seed;
  out.samples = config.uncertainty.samples;
  out.method = config.sweep.method;
  out.reading = config.road.softness_argument;
  for (const sim::SweepAxis& a : axes) out.axis_values.push_back(a.values);
  return out;
}

std::string sci(double v) {
  return core::formatted("%.10g", v);
}

std::string g3(double v) {
  return core::formatted("%.3g", v);
}

// Refuses `runs` sampled runs beyond the sweep budget (before any of them), saying how they
// add up (`how`) and what else than the samples to lower.
void check_sampled_runs(double runs, const std::string& how, const std::string& lower) {
  const BudgetLimits limits;
  if (runs <= limits.max_sweep_cells) return;
  throw ConfigError("[uncertainty] would take " + g3(runs) + " runs (" + how +
                    "), beyond the sweep budget of " + g3(limits.max_sweep_cells) +
                    ": refused before starting; lower uncertainty.samples or " + lower);
}

}  // namespace

void check_uncertainty_budget(const Config& config) {
  const UncertaintyConfig& u = config.uncertainty;
  // Per fit method (at most the two the program has): a map of points^2 cells per sample.
  const double methods = static_cast<double>(config.fit.options.methods.size());
  const double runs =
      methods * u.samples * (static_cast<double>(u.points) * u.points + config.cases.size());
  check_sampled_runs(runs,
                     g3(methods) + " fit methods x " + std::to_string(u.samples) + " samples x (" +
                         std::to_string(u.points) + " x " + std::to_string(u.points) + " cells + " +
                         std::to_string(config.cases.size()) + " cases)",
                     "uncertainty.points");
}

std::vector<sim::SweepAxis> uncertainty_axes(const Config& config) {
  std::vector<sim::SweepAxis> out;
  for (const char* name : {"wavelength_m", "damping_kg_s"}) {
    const sim::SweepAxis* axis = nullptr;
    std::string spacing;
    for (std::size_t i = 0; i < config.sweep.axes.size(); ++i) {
      if (config.sweep.axes[i].parameter == name) {
        axis = &config.sweep.axes[i];
        spacing = i < config.sweep.spacing.size() ? config.sweep.spacing[i] : "linear";
      }
    }
    if (!axis || config.sweep.axes.size() != 2) {
      throw ConfigError(
          "[uncertainty] maps the phase over wavelength_m and damping_kg_s: the [sweep] must "
          "have exactly those two axes");
    }
    const double from = axis->values.front(), to = axis->values.back();
    const int n = config.uncertainty.points;
    out.push_back({name, sim::spaced_values(from, to, n, spacing == "log")});
  }
  return out;
}

report::UncertaintyMethod count_phases(const Config& config, const std::string& method,
                                       const sim::SoftnessLaw& point,
                                       const std::vector<sim::SoftnessLaw>& laws,
                                       const std::vector<sim::SweepAxis>& axes,
                                       const core::FileCache& cache, const SweepRunOptions& sweep) {
  report::UncertaintyMethod m;
  m.method = method;
  m.samples = static_cast<int>(laws.size());
  sim::SolverOptions solver = config.solver;
  solver.method = config.sweep.method;

  // The cases: the estimate and every sample, all independent.
  struct Runs {
    report::CaseRun point;
    std::vector<report::CaseRun> samples;
  };
  std::vector<Runs> runs(config.cases.size());
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < config.cases.size(); ++i) {
    sim::Case c = config.cases[i];
    c.snapshots_s.clear();
    runs[i].point = {c.name, "fit: " + method, point, solver, c, {}, false};
    for (const sim::SoftnessLaw& law : laws) {
      runs[i].samples.push_back(
          {c.name, "fit: " + method + " (sampled)", law, solver, c, {}, false});
    }
  }
  for (Runs& r : runs) {
    tasks.push_back([&r, &config, &cache] { run_recorded(r.point, config, cache); });
    for (report::CaseRun& s : r.samples) {
      tasks.push_back([&s, &config, &cache] { run_recorded(s, config, cache); });
    }
  }
  core::run_parallel(tasks, sweep.jobs);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const sim::Case& c = config.cases[i];
    report::UncertainCase u{c.name, c.wavelength_m, c.damping_kg_s};
    if (runs[i].point.outcome.failed) {
      m.outcome = {true, "the estimate's run of case \"" + c.name +
                             "\" failed: " + runs[i].point.outcome.message};
      return m;
    }
    u.point_phase = runs[i].point.result.phase;
    u.point_growth_ratio = runs[i].point.result.growth_ratio;
    for (const report::CaseRun& s : runs[i].samples) {
      if (s.outcome.failed) {
        if (u.failed++ == 0) u.first_failure = s.outcome.message;
        continue;
      }
      u.growth_ratios.push_back(s.result.growth_ratio);
      ++u.counts[phase_index(s.result.phase)];
    }
    m.cases.push_back(std::move(u));
  }

  // The coarse map: the estimate, then each sample (each map runs its cells in parallel).
  try {
    for (const sim::SweepCell& cell : coarse_run(coarse_inputs(config, point, axes), sweep).cells) {
      m.point.push_back(cell.phase);
    }
  } catch (const sim::SolverError& e) {
    m.outcome = {true, std::string("the estimate's coarse map failed: ") + e.what()};
    return m;
  }
  sim::SweepInputs inputs = coarse_inputs(config, point, axes);
  count_map_phases(m, inputs, laws,
                   [&](const sim::SweepInputs& in) { return coarse_run(in, sweep); });
  return m;
}

void count_map_phases(report::UncertaintyMethod& m, sim::SweepInputs inputs,
                      const std::vector<sim::SoftnessLaw>& laws, const SweepRunner& run) {
  const std::size_t cells = sim::sweep_size(inputs);
  m.cells.assign(cells, {0, 0, 0});
  m.failed.assign(cells, 0);
  for (const sim::SoftnessLaw& law : laws) {
    core::throw_if_interrupted();
    inputs.law = law;
    try {
      const sim::SweepResult r = run(inputs);
      for (std::size_t k = 0; k < r.cells.size(); ++k) ++m.cells[k][phase_index(r.cells[k].phase)];
    } catch (const sim::SolverError&) {
      for (int& f : m.failed) ++f;
    }
  }
}

std::uint64_t law_seed(std::uint64_t seed, const std::string& method) {
  // The report's order of the methods: paper first.
  const std::uint64_t index = method == fit::kMethodPaper ? 1 : 2;
  return seed + 0x9E3779B97F4A7C15ULL * index;
}

void check_sweep_uncertainty(const Config& config) {
  const UncertaintyConfig& u = config.uncertainty;
  if (!u.enabled) return;
  if (config.softness.source != SoftnessSource::kFit) {
    throw ConfigError(
        "[uncertainty] in a sweep samples the fitted vehicle law: it needs softness.source = "
        "\"fit\" with softness.fit_file (the report samples the fit it runs itself)");
  }
  if (u.source != "covariance") {
    throw ConfigError(
        "uncertainty.source = \"monte-carlo\" in a sweep: fit.json keeps the refits' spread, "
        "not each refit; use \"covariance\" (the report samples its own refits)");
  }
  if (!config.traffic.empty()) {
    throw ConfigError("[uncertainty] in a sweep samples one vehicle's law, not mixed traffic");
  }
  if (u.points_given) {
    throw ConfigError(
        "uncertainty.points sets the report's coarse map; a sweep samples every cell of its own "
        "[sweep] axes, so it would be ignored: remove it (or run washboard report)");
  }
  uncertainty_axes(config);  // the sweep must be over wavelength_m and damping_kg_s
  double cells = 1;
  for (const sim::SweepAxis& a : config.sweep.axes) cells *= static_cast<double>(a.values.size());
  check_sampled_runs(cells * u.samples,
                     std::to_string(u.samples) + " samples x " + sci(cells) + " cells",
                     "the sweep counts");
}

std::vector<sim::SoftnessLaw> sweep_laws(const Config& config) {
  const UncertaintyConfig& u = config.uncertainty;
  std::vector<sim::SoftnessLaw> laws;
  try {
    fit::MethodResult estimate;
    estimate.name = config.softness.fit_method;
    const nlohmann::json fj = read_fit_json(config.softness.fit_file);
    estimate.vehicle = fit::vehicle_estimate_from_json(fj, estimate.name, config.softness.fit_file);
    laws = fit::sample_vehicle_laws(estimate, u.samples, law_seed(u.seed, estimate.name),
                                    fit::LawSampling::kCovariance);
  } catch (const fit::InputError& e) {
    throw ConfigError(e.what());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config.softness.fit_file + ": " + e.what());
  }
  return laws;
}

report::Uncertainty sweep_uncertainty(const Config& config, const sim::SweepInputs& inputs,
                                      const std::vector<sim::SoftnessLaw>& laws,
                                      const sim::SweepResult& point, const SweepRunner& run) {
  report::Uncertainty out = uncertainty_of(config, inputs.axes);
  report::UncertaintyMethod m;
  m.method = config.softness.fit_method;
  m.samples = static_cast<int>(laws.size());
  for (const sim::SweepCell& cell : point.cells) m.point.push_back(cell.phase);
  count_map_phases(m, inputs, laws, run);
  out.methods.push_back(std::move(m));
  return out;
}

void stage_uncertainty(report::Facts& data, const Config& config, const core::FileCache& cache,
                       const SweepRunOptions& sweep) {
  const UncertaintyConfig& u = config.uncertainty;
  if (!u.enabled) return;
  const std::vector<sim::SweepAxis> axes = uncertainty_axes(config);
  report::Uncertainty& out = data.uncertainty;
  out = uncertainty_of(config, axes);
  const fit::LawSampling sampling =
      u.source == "monte-carlo" ? fit::LawSampling::kMonteCarlo : fit::LawSampling::kCovariance;
  for (const fit::MethodResult& m : data.fit.methods) {
    if (m.status != "ok") continue;
    const sim::SoftnessLaw point = m.vehicle.law();
    std::vector<sim::SoftnessLaw> laws;
    try {
      const std::uint64_t seed = law_seed(u.seed, m.name);
      laws = fit::sample_vehicle_laws(m, u.samples, seed, sampling);
    } catch (const std::invalid_argument& e) {
      report::UncertaintyMethod failed;
      failed.method = m.name;
      failed.outcome = {true, e.what()};
      out.methods.push_back(std::move(failed));
      continue;
    }
    out.methods.push_back(count_phases(config, m.name, point, laws, axes, cache, sweep));
  }
}

}  // namespace washboard::app
