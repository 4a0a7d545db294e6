#include "app/sweep_command.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/budget.h"
#include "app/progress_line.h"
#include "app/softness.h"
#include "core/atomic_file.h"
#include "core/file_cache.h"
#include "core/interrupt.h"
#include "core/version.h"
#ifdef WASHBOARD_HAVE_MPI
#include "sim/mpi_sweep.h"
#endif

namespace washboard::app {
namespace fs = std::filesystem;

namespace {

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

}  // namespace

SweepOutcome compute_sweep(const Config& config, const SweepRunOptions& options,
                           const std::string& out_dir) {
  if (config.sweep.axes.empty()) throw ConfigError("the configuration has no [sweep] axes");
  require_sine_road(config, "a sweep");
  require_one_vehicle(config, "a sweep");
  check_sweep_budget(config);
  sim::SweepInputs inputs;
  inputs.vehicle = config.vehicle;
  inputs.road = config.road;
  inputs.law = vehicle_softness(config);
  inputs.solver = config.solver;
  inputs.solver.method = config.sweep.method;
  if (!config.cases.empty()) {
    inputs.base.wavelength_m = config.cases.front().wavelength_m;
    inputs.base.damping_kg_s = config.cases.front().damping_kg_s;
  }
  inputs.axes = config.sweep.axes;
  SweepOutcome outcome;
  for (const auto& axis : config.sweep.axes) {
    outcome.parameters.push_back(axis.parameter);
    outcome.axis_values.push_back(axis.values);
  }
  sim::SweepOptions sweep;
  sweep.jobs = options.jobs;
  sweep.rank = options.rank;
  sweep.ranks = options.ranks;
  sweep.cache_salt = core::cache_identity();
  if (options.use_cache) {
    sweep.cache_dir = core::usable_cache_directory(
        options.cache_dir.empty() ? core::default_cache_dir(out_dir) : options.cache_dir,
        options.rank == 0);
  }
  sweep.stop = &core::interrupt_flag();
  sweep.budget = run_control(nullptr);
  // Under MPI only rank 0 shows progress, and of its own share of the cells.
  ProgressLine line(options.ranks > 1 ? "sweep, rank 0 of " + std::to_string(options.ranks)
                                      : "sweep");
  if (options.progress) {
    sweep.progress = [&line](std::size_t done, std::size_t total) { line.update(done, total); };
  }
#ifdef WASHBOARD_HAVE_MPI
  outcome.result =
      options.ranks > 1 ? sim::mpi::run_sweep(inputs, sweep) : sim::run_sweep(inputs, sweep);
#else
  outcome.result = sim::run_sweep(inputs, sweep);
#endif
  if (outcome.result.interrupted) {
    std::size_t done = 0;
    for (bool d : outcome.result.done) done += d;
    throw core::Interrupted(
        "interrupted after " + std::to_string(done) + " of " +
        std::to_string(outcome.result.done.size()) +
        " cells; the finished cells are cached: run the same command again to resume");
  }
  return outcome;
}

std::string phase_csv(const Config& config, const SweepOutcome& sweep) {
  auto axis_of = [&](const std::string& name) -> int {
    for (std::size_t a = 0; a < sweep.parameters.size(); ++a) {
      if (sweep.parameters[a] == name) return static_cast<int>(a);
    }
    return -1;
  };
  const int wavelength_axis = axis_of("wavelength_m");
  const int damping_axis = axis_of("damping_kg_s");
  const double base_wavelength = config.cases.empty() ? 1.0 : config.cases.front().wavelength_m;
  const double base_damping = config.cases.empty() ? 2.0e4 : config.cases.front().damping_kg_s;
  std::ostringstream out;
  out << "wavelength_m,damping_kg_s,phase,growth_ratio,final_amplitude_m,half_amplitude_time_s,"
         "trend_ratio";
  for (const auto& p : sweep.parameters) {
    if (p != "wavelength_m" && p != "damping_kg_s") out << ',' << p;
  }
  out << '\n';
  for (const sim::SweepCell& cell : sweep.result.cells) {
    out << number(wavelength_axis >= 0 ? cell.values[wavelength_axis] : base_wavelength) << ','
        << number(damping_axis >= 0 ? cell.values[damping_axis] : base_damping) << ','
        << sim::to_string(cell.phase) << ',' << number(cell.growth_ratio) << ','
        << number(cell.final_amplitude_m) << ',' << number(cell.half_amplitude_time_s) << ','
        << number(cell.trend_ratio);
    for (std::size_t a = 0; a < sweep.parameters.size(); ++a) {
      if (static_cast<int>(a) != wavelength_axis && static_cast<int>(a) != damping_axis) {
        out << ',' << number(cell.values[a]);
      }
    }
    out << '\n';
  }
  return out.str();
}

std::string phase_json(const Config& config, const SweepOutcome& sweep) {
  nlohmann::json j;
  j["solver"] = sim::to_string(config.sweep.method);
  j["softness_argument"] =
      config.road.softness_argument == sim::SoftnessArgument::kHeight ? "height" : "settlement";
  nlohmann::json axes = nlohmann::json::array();
  for (std::size_t a = 0; a < sweep.parameters.size(); ++a) {
    axes.push_back({{"parameter", sweep.parameters[a]}, {"values", sweep.axis_values[a]}});
  }
  j["axes"] = axes;
  j["grid"] = {{"rule", sim::to_string(config.solver.grid)},
               {"cells_per_wavelength", config.solver.cells},
               {"resonance_cells", config.solver.resonance_cells}};
  nlohmann::json cells = nlohmann::json::array();
  long long updates = 0;
  double compute_s = 0;
  for (const sim::SweepCell& cell : sweep.result.cells) {
    cells.push_back({{"values", cell.values},
                     {"phase", sim::to_string(cell.phase)},
                     {"growth_ratio", cell.growth_ratio},
                     {"final_amplitude_m", cell.final_amplitude_m},
                     {"half_amplitude_time_s", cell.half_amplitude_time_s},
                     {"trend_ratio", cell.trend_ratio},
                     {"steps", cell.steps},
                     {"cell_updates", cell.cell_updates}});
    updates += cell.cell_updates;
    compute_s += cell.wall_s;
  }
  j["cells"] = cells;
  // Timings vary from run to run; everything above this key does not.
  j["timings"] = {{"wall_s", sweep.result.wall_s},
                  {"cell_compute_s", compute_s},
                  {"cells_computed", sweep.result.computed},
                  {"cells_from_cache", sweep.result.cached},
                  {"cell_updates", updates}};
  return j.dump(1) + "\n";
}

std::vector<std::string> run_sweep_command(const Config& config, const SweepRunOptions& options,
                                           const std::string& out_dir) {
  const SweepOutcome sweep = compute_sweep(config, options, out_dir);
  if (options.rank != 0) return {};  // MPI: rank 0 has every cell and writes the files
  const std::string csv = phase_csv(config, sweep);
  const std::string json = phase_json(config, sweep);
  core::ensure_directory(out_dir);
  const std::string csv_path = (fs::path(out_dir) / "phase.csv").string();
  const std::string json_path = (fs::path(out_dir) / "phase.json").string();
  core::write_files_atomic({{json_path, json}, {csv_path, csv}});
  return {csv_path, json_path};
}

}  // namespace washboard::app
