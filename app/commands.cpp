#include "app/commands.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/budget.h"
#include "core/atomic_file.h"
#include "core/file_cache.h"
#include "core/interrupt.h"
#include "core/physical_constants.h"
#include "core/task_pool.h"
#include "core/version.h"
#include "fit/input_error.h"
#include "fit/input_file.h"
#ifdef WASHBOARD_HAVE_MPI
#include "sim/mpi_sweep.h"
#endif
#include "sim/case_json.h"
#include "sim/solver.h"

namespace washboard::app {
namespace fs = std::filesystem;

namespace {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::string text;
  try {
    text = fit::read_input_file(path, fit::kJsonLimitBytes, what);
  } catch (const fit::InputError& e) {
    throw ConfigError(e.what());
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(path + ": " + what + " is not valid JSON (" + e.what() + ")");
  }
}

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

sim::SoftnessLaw vehicle_softness(const Config& config) {
  switch (config.softness.source) {
    case SoftnessSource::kTable1:
      return sim::SoftnessLaw{};
    case SoftnessSource::kCustom:
      return config.softness.custom;
    case SoftnessSource::kFit:
      break;
  }
  const std::string& path = config.softness.fit_file;
  const nlohmann::json fit = read_json_file(path, "the fit results (softness.fit_file)");
  const fit::VehicleLaw law = fit::vehicle_law_from_json(fit, config.softness.fit_method, path);
  return {law.alpha_per_mm, law.beta_per_mm, law.gamma_a, law.gamma_b};
}

std::string consolidation_text(const std::string& data_file) {
  if (data_file.empty()) return fit::synthesize_csv(fit::SynthRecipe{});
  return fit::read_input_file(data_file, fit::kCsvLimitBytes, "the consolidation data");
}

fit::Dataset parse_consolidation_data(const std::string& text, const std::string& data_file) {
  return fit::parse_consolidation_csv(text, data_file.empty() ? kBuiltinDataName : data_file);
}

fit::FitReport compute_fit(const Config& config, const std::string& data_file) {
  return compute_fit(config, parse_consolidation_data(consolidation_text(data_file), data_file));
}

fit::FitReport compute_fit(const Config& config, const fit::Dataset& data) {
  fit::FitOptions options = config.fit.options;
  options.vehicle_pressure_Pa =
      config.vehicle.mass_kg * core::kStandardGravity_m_s2 / config.vehicle.contact_area_m2;
  options.stop = &core::interrupt_flag();
  // The truth is known only for data this recipe made: same seed, said so in the header.
  std::optional<fit::SynthRecipe> recipe;
  if (data.synthetic) {
    recipe = load_synth_recipe(config.fit.synth_recipe_file);
    const auto seed = data.metadata.find("seed");
    if (seed == data.metadata.end() || seed->second != std::to_string(recipe->seed)) recipe.reset();
  }
  return fit::fit_consolidation(data, options, recipe ? &*recipe : nullptr);
}

std::string run_fit_command(const Config& config, const std::string& data_file,
                            const std::string& out_dir) {
  const fit::FitReport report = compute_fit(config, data_file);
  fit::require_success(report);  // a method that did not converge: exit 1, no fit.json
  core::throw_if_interrupted();
  const std::string text = fit::to_json_text(report);
  const core::NewDirectoryGuard new_directory(out_dir);
  core::ensure_directory(out_dir);
  const std::string path = (fs::path(out_dir) / "fit.json").string();
  core::write_file_atomic(path, text);
  return path;
}

void run_synth_command(const std::string& recipe_file, const std::string& out_csv) {
  const std::string text = fit::synthesize_csv(load_synth_recipe(recipe_file));
  core::throw_if_interrupted();
  if (out_csv == "-") return core::write_standard_output(text);
  std::error_code ec;
  if (!recipe_file.empty() && fs::equivalent(recipe_file, out_csv, ec)) {
    throw ConfigError(out_csv + ": is the recipe file (--config); choose another --out");
  }
  const fs::path out(out_csv);
  const core::NewDirectoryGuard new_directory(out.parent_path().string());
  if (out.has_parent_path()) core::ensure_directory(out.parent_path().string());
  core::write_file_atomic(out_csv, text);
}

void check_snapshot_times(const Config& config, const sim::Case& c) {
  // In order and each once: the profiles are written and drawn in the order given, and a
  // repeated time would be a second copy of one profile under two entries.
  for (std::size_t i = 1; i < c.snapshots_s.size(); ++i) {
    if (!(c.snapshots_s[i] > c.snapshots_s[i - 1])) {
      throw ConfigError("case \"" + c.name + "\": snapshots_s must increase strictly, but " +
                        number_text(c.snapshots_s[i]) + " s follows " +
                        number_text(c.snapshots_s[i - 1]) + " s");
    }
  }
  for (double t : c.snapshots_s) {
    if (t > config.solver.duration_s) {
      throw ConfigError("case \"" + c.name + "\": snapshot time " + number_text(t) +
                        " s is after the end of the run (solver.duration_s = " +
                        number_text(config.solver.duration_s) + " s)");
    }
  }
}

std::vector<std::string> run_sim(const Config& config, const std::vector<std::string>& case_names,
                                 const std::string& out_dir, int jobs) {
  std::vector<const sim::Case*> cases;
  if (case_names.empty()) {
    for (const auto& c : config.cases) cases.push_back(&c);
  } else {
    for (const auto& name : case_names) {
      const sim::Case* c = config.find_case(name);
      if (!c) throw ConfigError("--case " + name + ": no such case in the configuration");
      cases.push_back(c);
    }
  }
  if (cases.empty()) throw ConfigError("the configuration has no [[case]] to run");
  for (const sim::Case* c : cases) check_snapshot_times(config, *c);
  check_sim_budget(config, case_names);
  const sim::SoftnessLaw law = vehicle_softness(config);

  // Cases are independent: one per thread; every file is written only once all succeeded.
  std::vector<std::pair<std::string, std::string>> outputs(cases.size());
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    tasks.push_back([&, i] {
      const sim::Case& c = *cases[i];
      sim::CaseResult result;
      try {
        result = sim::run_case(config.vehicle, config.road, law, config.solver, c,
                               run_control(&core::interrupt_flag()));
      } catch (const sim::SolverError& e) {
        throw sim::SolverError("case \"" + c.name + "\" (" + sim::to_string(config.solver.method) +
                               "): " + e.what());
      }
      const nlohmann::json json =
          sim::case_to_json(config.vehicle, config.road, law, config.solver, c, result);
      outputs[i] = {(fs::path(out_dir) / (c.name + ".json")).string(), json.dump(1) + "\n"};
    });
  }
  core::run_parallel(tasks, jobs);
  core::throw_if_interrupted();
  const core::NewDirectoryGuard new_directory(out_dir);
  core::ensure_directory(out_dir);
  core::write_files_atomic(outputs);
  std::vector<std::string> written;
  for (const auto& [path, text] : outputs) written.push_back(path);
  return written;
}

}  // namespace washboard::app

namespace washboard::app {

namespace {

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

// One line, rewritten in place: cells done, rate, ETA.
class ProgressLine {
 public:
  explicit ProgressLine(std::string stage) : stage_(std::move(stage)), start_(clock::now()) {}
  void update(std::size_t done, std::size_t total) {
    const double elapsed = std::chrono::duration<double>(clock::now() - start_).count();
    if (done < total && elapsed - last_ < 0.2) return;
    last_ = elapsed;
    const double rate = elapsed > 0 ? done / elapsed : 0;
    const double eta = rate > 0 ? (total - done) / rate : 0;
    std::fprintf(stderr, "\r%s: %zu/%zu cells, %.1f cells/s, ETA %.0f s   ", stage_.c_str(), done,
                 total, rate, eta);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  using clock = std::chrono::steady_clock;
  std::string stage_;
  clock::time_point start_;
  double last_ = -1;
};

}  // namespace

std::string default_cache_dir(const std::string& out_dir) {
  fs::path out = fs::absolute(out_dir).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();
  return (out.parent_path() / ".washboard-cache").string();
}

SweepOutcome compute_sweep(const Config& config, const SweepRunOptions& options,
                           const std::string& out_dir) {
  if (config.sweep.axes.empty()) throw ConfigError("the configuration has no [sweep] axes");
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
        options.cache_dir.empty() ? default_cache_dir(out_dir) : options.cache_dir,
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
  out << "wavelength_m,damping_kg_s,phase,growth_ratio,final_amplitude_m,half_amplitude_time_s";
  for (const auto& p : sweep.parameters) {
    if (p != "wavelength_m" && p != "damping_kg_s") out << ',' << p;
  }
  out << '\n';
  for (const sim::SweepCell& cell : sweep.result.cells) {
    out << number(wavelength_axis >= 0 ? cell.values[wavelength_axis] : base_wavelength) << ','
        << number(damping_axis >= 0 ? cell.values[damping_axis] : base_damping) << ','
        << sim::to_string(cell.phase) << ',' << number(cell.growth_ratio) << ','
        << number(cell.final_amplitude_m) << ',' << number(cell.half_amplitude_time_s);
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
  nlohmann::json cells = nlohmann::json::array();
  long long updates = 0;
  double compute_s = 0;
  for (const sim::SweepCell& cell : sweep.result.cells) {
    cells.push_back({{"values", cell.values},
                     {"phase", sim::to_string(cell.phase)},
                     {"growth_ratio", cell.growth_ratio},
                     {"final_amplitude_m", cell.final_amplitude_m},
                     {"half_amplitude_time_s", cell.half_amplitude_time_s},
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
