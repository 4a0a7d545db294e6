#include "pipeline/report.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <limits>
#include <mutex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "config/budget.h"
#include "config/softness.h"
#include "core/atomic_file.h"
#include "core/file_cache.h"
#include "core/interrupt.h"
#include "core/replaced_directory.h"
#include "core/sha256.h"
#include "core/task_pool.h"
#include "core/version.h"
#include "pipeline/case_cache.h"
#include "pipeline/contact.h"
#include "pipeline/fit.h"
#include "pipeline/grading.h"
#include "pipeline/map_checks.h"
#include "pipeline/mixed_traffic.h"
#include "pipeline/onset.h"
#include "pipeline/roughness_scan.h"
#include "pipeline/sensitivity.h"
#include "pipeline/stripes.h"
#include "pipeline/sweep.h"
#include "pipeline/uncertainty.h"
#include "pipeline/wavelength_selection.h"
#include "render/canvas.h"
#include "render/error.h"
#include "render/gl_context.h"
#include "report/findings.h"
#include "report/page.h"
#include "report/paper_cases.h"
#include "sim/case_json.h"
#include "sim/linear_theory.h"
#include "sim/sweep.h"

namespace washboard::app {
namespace fs = std::filesystem;

using report::CaseRun;
using report::Facts;
using report::HeunCheck;
using report::LinearCheck;
using report::Outcome;
using report::paper_cases;
using report::PaperCase;
using report::PhaseMap;

namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point start) {
  return std::chrono::duration<double>(clock_type::now() - start).count();
}

class Stages {
 public:
  explicit Stages(bool quiet) : quiet_(quiet) {}
  void begin(const std::string& name) {
    name_ = name;
    start_ = clock_type::now();
    if (!quiet_) std::fprintf(stderr, "washboard: %s ...\n", name.c_str());
  }
  void end(Facts& data) {
    const double s = seconds_since(start_);
    data.timings.emplace_back(name_, s);
    if (!quiet_) std::fprintf(stderr, "washboard: %s done in %.2f s\n", name_.c_str(), s);
  }

 private:
  bool quiet_;
  std::string name_;
  clock_type::time_point start_;
};

std::string law_name(const Config& config) {
  switch (config.softness.source) {
    case SoftnessSource::kTable1:
      return "Table 1";
    case SoftnessSource::kCustom:
      return "custom";
    case SoftnessSource::kFit:
      return "fit: " + config.softness.fit_method;
  }
  return "?";
}

// The fit stage, from the stage cache when its inputs and code are the same (pipeline/fit.h):
// with 200 Monte-Carlo re-fits it took about a second of a warm report's two.
void stage_fit(Facts& data, const Config& c, const core::FileCache& cache) {
  data.data_file = c.fit.data_file;
  data.data_name = c.fit.data_file.empty() ? std::string(kBuiltinDataName)
                                           : fs::path(c.fit.data_file).filename().string();
  // Read once (the data may come through a FIFO): the same bytes are fitted and hashed.
  const std::string text = consolidation_text(c.fit.data_file);
  data.fit = cached_fit(c, text, c.fit.data_file, cache);
  data.data_sha256 = core::sha256_hex(text);
  core::throw_if_interrupted();
  // A method the configuration takes its softness law from must succeed; any other is
  // shown as failed.
  for (const fit::MethodResult& m : data.fit.methods) {
    if (!m.failure.empty() && c.softness.source == SoftnessSource::kFit &&
        m.name == c.softness.fit_method) {
      throw fit::FitError(data.fit.source + ": fit method " + m.name +
                          " (softness.fit_method): " + m.failure);
    }
  }
  data.fit_json = fit::to_json_text(data.fit);
}

void stage_cases(Facts& data, const Config& config, const core::FileCache& cache, int jobs) {
  const sim::SoftnessLaw law = vehicle_softness(config);
  for (const sim::Case& c : config.cases) {
    data.cases.push_back({c.name, law_name(config), law, config.solver, c, {}, false});
    sim::SolverOptions quasi = config.solver;
    quasi.method = sim::Method::kQuasiStatic;
    data.cases_quasi.push_back({c.name, law_name(config), law, quasi, c, {}, false});
    for (const fit::MethodResult& m : data.fit.methods) {
      if (m.status != "ok") continue;
      const sim::SoftnessLaw fitted = m.vehicle.law();
      sim::Case fc = c;
      fc.snapshots_s.clear();
      data.cases_fitted.push_back({c.name, "fit: " + m.name, fitted, quasi, fc, {}, false});
    }
  }
  std::vector<std::function<void()>> tasks;
  for (CaseRun& run : data.cases) {
    tasks.push_back([&run, &config, &cache] {
      try {
        run_cached(run, config, cache);
      } catch (const sim::SolverError& e) {
        throw sim::SolverError("case \"" + run.name + "\" (" + sim::to_string(run.solver.method) +
                               ", " + run.law + "): " + e.what());
      }
    });
  }
  // The agreement and fitted-law runs are the report's own: a failure is a finding.
  for (auto* list : {&data.cases_quasi, &data.cases_fitted}) {
    for (CaseRun& run : *list) {
      tasks.push_back([&run, &config, &cache] { run_recorded(run, config, cache); });
    }
  }
  // The paper's cases in both readings of c's argument, quasi-static: which reading gives
  // the paper's stated outcome is a finding (docs/model.md §2.4 a).
  Config readings[2] = {config, config};
  readings[0].road.softness_argument = sim::SoftnessArgument::kHeight;
  readings[1].road.softness_argument = sim::SoftnessArgument::kSettlement;
  // The paper's loop of one wavelength: its cases are at λ = 1 m, whatever road.length_m holds.
  readings[0].road.length_m = readings[1].road.length_m = 0;
  // The paper's grid (64 cells per wavelength by default): this is the paper's check.
  sim::SolverOptions quasi = config.solver;
  quasi.method = sim::Method::kQuasiStatic;
  quasi.grid = sim::Grid::kPerWavelength;
  for (const Config& reading : readings) {
    for (const PaperCase& p : paper_cases()) {
      const sim::Case c{p.name, p.wavelength_m, p.damping_kg_s, {}};
      data.readings.push_back({reading.road.softness_argument,
                               p.stated,
                               {p.name, law_name(config), law, quasi, c, {}, false}});
    }
  }
  for (std::size_t i = 0; i < data.readings.size(); ++i) {
    const Config& reading = readings[i / paper_cases().size()];
    tasks.push_back(
        [&data, i, &reading, &cache] { run_recorded(data.readings[i].run, reading, cache); });
  }
  core::run_parallel(tasks, jobs);
}

// The linear-theory check: constant softness, tiny amplitude; both solvers against sigma.
void stage_checks(Facts& data, const Config& config, const core::FileCache& cache, int jobs) {
  using Linear = sim::LinearCheckRun;
  const double damping = config.cases.empty() ? 2.0e4 : config.cases.front().damping_kg_s;
  const std::vector<double> wavenumbers = {0.35, 0.5, 0.65, 0.8, 0.9, 1.1, 1.3, 1.6};
  Config linear_config = config;
  linear_config.road.initial_amplitude_m = Linear::kInitialAmplitude_m;
  linear_config.road.length_m = 0;  // one wavelength: sigma(k) is the growth of that one mode
  struct Pending {
    LinearCheck row;
    CaseRun mac, quasi;
    double fit_from_s = 0;
  };
  std::vector<Pending> pending(wavenumbers.size());
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < wavenumbers.size(); ++i) {
    Pending& p = pending[i];
    const double lambda =
        2 * M_PI * config.vehicle.speed_m_s / (wavenumbers[i] * config.vehicle.omega0_rad_s);
    sim::SolverOptions base = config.solver;
    base.method = sim::Method::kMacCormack;
    const Linear mac = sim::linear_check_run(config.vehicle, config.road, base, lambda, damping);
    base.method = sim::Method::kQuasiStatic;
    const Linear quasi = sim::linear_check_run(config.vehicle, config.road, base, lambda, damping);
    data.linear_design = {Linear::kMu, mac.c_m_per_Pa_s, Linear::kInitialAmplitude_m, damping,
                          Linear::kCells};
    p.row.wavelength_m = lambda;
    p.row.damping_kg_s = damping;
    p.row.wavenumber = wavenumbers[i];
    p.row.analytic_per_s = mac.analytic_per_s;
    p.fit_from_s = mac.fit_from_s;
    p.mac = {"linear", "constant", mac.law, mac.solver, mac.c, {}, false};
    p.quasi = {"linear", "constant", quasi.law, quasi.solver, quasi.c, {}, false};
    tasks.push_back([&p, &linear_config, &cache] { run_recorded(p.mac, linear_config, cache); });
    tasks.push_back([&p, &linear_config, &cache] { run_recorded(p.quasi, linear_config, cache); });
  }
  // The appendix scheme on the first case: expected to blow up within seconds of road time.
  data.heun.duration_s = 60.0;
  if (!config.cases.empty()) {
    tasks.push_back([&data, &config] {
      sim::SolverOptions heun = config.solver;
      heun.method = sim::Method::kHeunCentral;
      heun.duration_s = data.heun.duration_s;
      sim::Case k = config.cases.front();
      k.snapshots_s.clear();
      try {
        sim::run_case(config.vehicle, config.road, vehicle_softness(config), heun, k,
                      run_control(&core::interrupt_flag()));
        data.heun.message =
            "heun-central ran " + std::to_string(heun.duration_s) + " s without blowing up";
      } catch (const sim::SolverError& e) {
        data.heun.blew_up = true;
        data.heun.message = e.what();
      } catch (const core::Interrupted&) {
        throw;  // an interrupt is never a finding
      } catch (const std::exception& e) {
        data.heun.outcome = {true, e.what()};
        data.heun.message = e.what();
      }
    });
  }
  core::run_parallel(tasks, jobs);
  for (Pending& p : pending) {
    const double from = p.fit_from_s;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    p.row.maccormack_per_s =
        p.mac.outcome.failed ? nan : sim::measured_growth_rate_per_s(p.mac.result, from);
    p.row.quasi_static_per_s =
        p.quasi.outcome.failed ? nan : sim::measured_growth_rate_per_s(p.quasi.result, from);
    for (const CaseRun* run : {&p.mac, &p.quasi}) {
      if (run->outcome.failed && !p.row.outcome.failed) {
        p.row.outcome = {
            true, std::string(sim::to_string(run->solver.method)) + ": " + run->outcome.message};
      }
    }
    data.linear.push_back(p.row);
  }
}

// A sweep's cells and data files as the report keeps them.
PhaseMap phase_map(const Config& config, const SweepOutcome& s) {
  PhaseMap map{s.parameters, s.axis_values,        {},
               s.result,     phase_csv(config, s), phase_json(config, s)};
  map.spacing = config.sweep.spacing;
  return map;
}

// How the report's sweeps run: its jobs, and the cache of cells beside the stage cache.
SweepRunOptions report_sweep_options(const ReportOptions& options, const std::string& cache_dir) {
  SweepRunOptions sweep;
  sweep.jobs = options.jobs;
  sweep.use_cache = !cache_dir.empty();  // off too when it cannot be written
  sweep.cache_dir = cache_dir.empty() ? "" : (fs::path(cache_dir) / "cells").string();
  sweep.progress = options.progress;
  return sweep;
}

void stage_sweeps(Facts& data, const Config& config, const ReportOptions& options,
                  const std::string& cache_dir) {
  const SweepRunOptions sweep = report_sweep_options(options, cache_dir);
  // Each map is labelled with the reading it was computed with, whatever the configuration's.
  Config height = config;
  height.road.softness_argument = sim::SoftnessArgument::kHeight;
  Config settlement = config;
  settlement.road.softness_argument = sim::SoftnessArgument::kSettlement;
  data.sweep_height = phase_map(height, compute_sweep(height, sweep, options.out_dir));
  data.sweep_settlement = phase_map(settlement, compute_sweep(settlement, sweep, options.out_dir));
  // The two maps' checks side by side: a check of a few MacCormack cells keeps only as many
  // cores busy as it has cells.
  std::vector<std::function<void()>> checks = {
      [&] { check_phase_map(data.sweep_height, height, sweep, options.out_dir); },
      [&] { check_phase_map(data.sweep_settlement, settlement, sweep, options.out_dir); }};
  core::run_parallel(checks, 2);
}

}  // namespace

ReportOutcome build_report(const Config& config, const ReportOptions& options) {
  const auto start = clock_type::now();
  const int jobs = options.jobs > 0 ? options.jobs : core::available_cpus();
  if (config.cases.empty()) throw ConfigError("the report needs at least one [[case]]");
  if (config.sweep.axes.empty()) throw ConfigError("the report needs [sweep] axes");
  require_sine_road(config, "the report");
  require_one_vehicle(config, "the report");
  require_bilateral_contact(config, "the report");
  for (const sim::Case& c : config.cases) check_snapshot_times(config, c);
  // Absurd sizes, a bad SOURCE_DATE_EPOCH: bad input, refused before any work.
  check_sim_budget(config, {});
  check_sweep_budget(config);
  check_solver_checks_budget(config, solver_check_cases(config), 2);
  if (config.uncertainty.enabled) {
    uncertainty_axes(config);  // the sweep it needs, or exit 2
    check_uncertainty_budget(config);
  }
  check_stripes_budget(config);
  check_sensitivity_budget(config);
  check_grading_budget(config);
  check_onset_budget(config);
  check_contact_budget(config);
  std::vector<report::MeasuredProfile> measured = measured_profiles(config);
  report::build_epoch_s();
  const std::string wanted_cache =
      options.use_cache ? core::cache_dir_for(options.cache_dir, options.out_dir) : "";
  // Before any work: a directory of anyone else's files is refused, never emptied.
  std::vector<std::string> inputs = {config.source_file, config.fit.data_file,
                                     config.softness.fit_file, config.fit.synth_recipe_file};
  inputs.insert(inputs.end(), config.profiles.files.begin(), config.profiles.files.end());
  const std::string target =
      core::check_directory_target(options.out_dir, core::kReportDirectory, inputs, wanted_cache);
  const std::string cache_dir = core::usable_cache_directory(wanted_cache);
  core::trim_cache(cache_dir, options.cache_limit_bytes, !options.quiet);
  const core::NewDirectoryGuard new_parent(target), new_cache(cache_dir, true);
  const core::FileCache cache(cache_dir.empty() ? "" : (fs::path(cache_dir) / "stages").string());

  // The GL backend is tried before any computing: a report that cannot draw its figures
  // says so now, not after its runs. The process's first context is kept for the figures.
  try {
    render::shared_gl_context();
  } catch (const render::RenderError& e) {
    throw render::RenderError(std::string("the figures' GL backend, tried before computing: ") +
                              e.what());
  }
  // The figures' GL contexts are made, and llvmpipe's shaders built, while the fit runs: a
  // core's 0.1-0.2 s that the figures would otherwise wait for. Its error, if any, is the
  // figures' (get() below).
  const std::size_t contexts = std::size_t(std::min(jobs, core::available_cpus()));
  std::future<void> drawing = std::async(std::launch::async, render::prepare_drawing, contexts);
  Facts data;
  data.settings = {config.vehicle,
                   config.road,
                   config.solver,
                   config.sweep.method,
                   config.fit.options,
                   config.source_file,
                   config.effective_toml,
                   config.sha256,
                   config.traffic_clock.traffic,
                   config.traffic_clock.trigger_depth_m};
  Stages stages(options.quiet);
  stages.begin("fit");
  stage_fit(data, config, cache);
  stages.end(data);
  stages.begin("cases");
  stage_cases(data, config, cache, jobs);
  stages.end(data);
  stages.begin("sweeps");
  stage_sweeps(data, config, options, cache_dir);
  stages.end(data);
  if (config.uncertainty.enabled) {
    stages.begin("uncertainty");
    stage_uncertainty(data, config, cache, report_sweep_options(options, cache_dir));
    stages.end(data);
  }
  if (config.mixed_traffic.enabled) {
    stages.begin("mixed traffic");
    stage_mixed_traffic(data, config, jobs);
    stages.end(data);
  }
  stages.begin("wavelength selection");
  stage_wavelength_selection(data, config, cache, jobs, std::move(measured));
  stages.end(data);
  if (config.stripes.enabled) {
    stages.begin("stripes");
    stage_stripes(data, config, report_sweep_options(options, cache_dir), options.out_dir);
    stages.end(data);
  }
  if (config.sensitivity.enabled) {
    stages.begin("sensitivity");
    stage_sensitivity(data, config, cache, jobs);
    stages.end(data);
  }
  // After the cases (their readings' runs) and the uncertainty stage (its P(corrugated)).
  stages.begin("grading");
  stage_grading(data, config, cache, jobs);
  stages.end(data);
  stages.begin("roughness scan");
  stage_roughness_scan(data, config, cache, jobs);
  stages.end(data);
  if (config.onset.enabled) {
    stages.begin("onset");
    stage_onset(data, config, report_sweep_options(options, cache_dir), options.out_dir);
    stages.end(data);
  }
  // After the sweeps: its column is the configured reading's map's.
  if (config.contact.enabled) {
    stages.begin("contact");
    stage_contact(data, config, cache, jobs);
    stages.end(data);
  }
  stages.begin("checks");
  stage_checks(data, config, cache, jobs);
  stages.end(data);

  stages.begin("figures and page");
  drawing.get();
  data.provenance = report::collect_provenance();
  const std::string staging = core::make_staging_directory(target);
  try {
    // Figures are drawn on every job, each thread in a GL context of its own, on llvmpipe too:
    // it threads each figure across the cores itself, but a figure's serial parts (layout,
    // read-back, PNG encoding) overlap. bench_render BM_AllFigures, 12 figures on 2 cores:
    // 230 ms on one thread, 162 ms on two, 159 ms on three (with 4x multisampling, before,
    // 320 ms on one and 396 ms on two: one thread was drawn on then).
    report::write_report_files(data, {options.single_file, jobs}, staging, seconds_since(start));
    core::write_directory_marker(staging, core::kReportDirectory);
    stages.end(data);
    core::throw_if_interrupted();  // the last moment the previous report can still be kept
    // Files put there meanwhile.
    core::check_directory_target(options.out_dir, core::kReportDirectory, inputs, cache_dir);
    core::replace_directory(staging, target);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    throw;
  }
  return {options.out_dir, report::report_failures(data)};
}

}  // namespace washboard::app
